/* vof_extract.c — droplets from a field (docs/vof.md, "Rules").
 *
 * Both rules first label the connected components of the cells above the
 * threshold: union-find (union by size, path halving) over the interior
 * faces, so a cell is joined to whatever cells share a face with it — on an
 * adaptive grid a coarse cell meets each of its finer neighbours through
 * its own face. Components are numbered by their first cell. Then
 *   components: a component of at most max_cells cells becomes one sphere,
 *     volume V = Σ α·V_cell, centre = Σ α·V_cell·x / V (accumulated relative
 *     to the component's first cell, so distant grids lose no digits);
 *     radius (3V / 4π)^(1/3);
 *   paper: a cell above whose face neighbours are all at or below the
 *     threshold (a component of one cell) becomes a sphere of volume α·V at
 *     its centre. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "vof_internal.h"

const char *dr_vof_rule_name(dr_vof_rule rule)
{
    switch (rule) {
    case DR_VOF_RULE_COMPONENTS: return "components";
    case DR_VOF_RULE_PAPER: return "paper";
    }
    return NULL;
}

static uint32_t find_root(uint32_t *parent, uint32_t i)
{
    while (parent[i] != i) {
        parent[i] = parent[parent[i]];
        i = parent[i];
    }
    return i;
}

typedef struct comp {
    size_t cells;
    double w;       /* Σ α·V */
    double wx[3];   /* Σ α·V·(x − ref) */
    double ref[3];  /* the first cell's centre */
} comp;

static const double four_thirds_pi = 4.18879020478639098461685784437;

static double sphere_radius(double volume)
{
    return cbrt(volume / four_thirds_pi);
}

dr_status dr_vof_extract(const dr_vof_field *f, const dr_vof_extract_desc *desc,
                         dr_droplet **droplets, size_t *count, dr_vof_extract_stats *stats,
                         dr_error *err)
{
    if (!droplets || !count)
        return dr_error_set(err, DR_ERR_INVALID, "dr_vof_extract: NULL output");
    *droplets = NULL;
    *count = 0;
    if (!f)
        return dr_error_set(err, DR_ERR_INVALID, "dr_vof_extract: no field");
    dr_vof_extract_desc d = {0};
    if (desc)
        d = *desc;
    if (d.rule != DR_VOF_RULE_COMPONENTS && d.rule != DR_VOF_RULE_PAPER)
        return dr_error_set(err, DR_ERR_INVALID, "dr_vof_extract: unknown rule %d", (int)d.rule);
    if (d.threshold == 0.0)
        d.threshold = DR_VOF_DEFAULT_THRESHOLD;
    /* α lies in [0, 1]: a threshold of 1 or more leaves no cell liquid. */
    if (!isfinite(d.threshold) || !(d.threshold > 0.0 && d.threshold < 1.0))
        return dr_error_set(err, DR_ERR_INVALID,
                            "dr_vof_extract: the threshold must be in (0, 1) (got %g)",
                            d.threshold);
    if (!d.max_cells)
        d.max_cells = DR_VOF_DEFAULT_MAX_COMPONENT_CELLS;
    if (!d.max_droplets)
        d.max_droplets = 100000000;
    vof_budget b = {d.max_memory_bytes ? d.max_memory_bytes : DR_VOF_DEFAULT_MAX_MEMORY, 0,
                    f->source, err};
    dr_vof_extract_stats st;
    memset(&st, 0, sizeof st);
    st.rule = d.rule;
    st.threshold = d.threshold;
    st.max_cells = d.max_cells;
    st.cells = f->n;

    size_t n = f->n;
    const uint32_t none = UINT32_MAX;
    uint32_t *parent = vof_alloc(&b, n, sizeof *parent, "component labels");
    uint32_t *size_or_id = parent ? vof_alloc(&b, n, sizeof *size_or_id, "component sizes") : NULL;
    uint8_t *touched = size_or_id && d.rule == DR_VOF_RULE_PAPER
                           ? vof_calloc(&b, n, 1, "neighbour flags")
                           : NULL;
    enum { BLOCK = 4096 };
    uint32_t *buf = size_or_id ? vof_alloc(&b, 2 * BLOCK, sizeof *buf, "face pairs") : NULL;
    comp *comps = NULL;
    dr_droplet *out = NULL;
    dr_status s = DR_OK;
    if (!parent || !size_or_id || !buf || (d.rule == DR_VOF_RULE_PAPER && !touched)) {
        s = DR_ERR_NOMEM;
        goto done;
    }
    for (size_t i = 0; i < n; i++) {
        int above = f->alpha[i] > d.threshold;
        parent[i] = above ? (uint32_t)i : none;
        size_or_id[i] = 1;
        st.cells_above += (size_t)above;
        double c[3], v;
        vof_cell_geometry(f, i, c, &v);
        st.liquid_volume += f->alpha[i] * v;
    }
    size_t cursor = 0, got;
    while ((got = vof_pairs_next(f, &cursor, buf, BLOCK)) > 0)
        for (size_t k = 0; k < got; k++) {
            uint32_t a = buf[2 * k], c = buf[2 * k + 1];
            if (parent[a] == none || parent[c] == none)
                continue;
            if (touched)
                touched[a] = touched[c] = 1;
            uint32_t ra = find_root(parent, a), rc = find_root(parent, c);
            if (ra == rc)
                continue;
            if (size_or_id[ra] < size_or_id[rc]) {
                uint32_t t = ra;
                ra = rc;
                rc = t;
            }
            parent[rc] = ra;
            size_or_id[ra] += size_or_id[rc];
        }
    /* Number the components by their first cell: size_or_id[root] becomes
     * the id with the top bit set (sizes, < 2^31, are recounted below). */
    size_t nc = 0;
    for (size_t i = 0; i < n; i++)
        if (parent[i] == (uint32_t)i)
            nc++;
    st.components = nc;
    if (!(comps = vof_calloc(&b, nc ? nc : 1, sizeof *comps, "components"))) {
        s = DR_ERR_NOMEM;
        goto done;
    }
    size_t next = 0;
    for (size_t i = 0; i < n; i++) {
        if (parent[i] == none)
            continue;
        uint32_t r = find_root(parent, (uint32_t)i);
        if (!(size_or_id[r] & 0x80000000u))
            size_or_id[r] = (uint32_t)next++ | 0x80000000u;
        comp *c = &comps[size_or_id[r] & 0x7fffffffu];
        double x[3], v;
        vof_cell_geometry(f, i, x, &v);
        if (c->cells == 0)
            memcpy(c->ref, x, sizeof x);
        double w = f->alpha[i] * v;
        c->cells++;
        c->w += w;
        for (int a = 0; a < 3; a++)
            c->wx[a] += w * (x[a] - c->ref[a]);
    }
    size_t want = 0;
    for (size_t k = 0; k < nc; k++) {
        size_t cells = comps[k].cells;
        int bin = 0;
        while (bin + 1 < DR_VOF_HISTOGRAM_BINS && cells >> (bin + 1))
            bin++;
        st.cells_histogram[bin]++;
        st.largest_component_cells = cells > st.largest_component_cells ? cells : st.largest_component_cells;
        if (d.rule == DR_VOF_RULE_COMPONENTS) {
            if (cells > d.max_cells) {
                st.bulk_components++;
                st.bulk_cells += cells;
                st.bulk_volume += comps[k].w;
            } else {
                want++;
            }
        }
    }
    if (d.rule == DR_VOF_RULE_PAPER)
        for (size_t i = 0; i < n; i++) {
            if (parent[i] == none)
                continue;
            if (touched[i])
                st.paper_skipped++;
            else
                want++;
        }
    if (want > d.max_droplets) {
        s = dr_error_set(err, DR_ERR_NOMEM, "%s: %zu droplets exceed the limit of %zu (max_droplets)",
                         f->source, want, d.max_droplets);
        goto done;
    }
    if (want && !(out = vof_alloc(&b, want, sizeof *out, "droplets"))) {
        s = DR_ERR_NOMEM;
        goto done;
    }
    size_t m = 0;
    if (d.rule == DR_VOF_RULE_COMPONENTS) {
        for (size_t k = 0; k < nc; k++) {
            const comp *c = &comps[k];
            if (c->cells > d.max_cells)
                continue;
            out[m].center.x = c->ref[0] + c->wx[0] / c->w;
            out[m].center.y = c->ref[1] + c->wx[1] / c->w;
            out[m].center.z = c->ref[2] + c->wx[2] / c->w;
            out[m].radius = sphere_radius(c->w);
            st.droplet_volume += c->w;
            m++;
        }
    } else {
        for (size_t i = 0; i < n; i++) {
            if (parent[i] == none || touched[i])
                continue;
            double x[3], v;
            vof_cell_geometry(f, i, x, &v);
            double w = f->alpha[i] * v;
            out[m].center.x = x[0];
            out[m].center.y = x[1];
            out[m].center.z = x[2];
            out[m].radius = sphere_radius(w);
            st.droplet_volume += w;
            m++;
        }
    }
    for (size_t k = 0; k < m; k++)
        if (!(out[k].radius > 0.0) || !isfinite(out[k].radius) || !isfinite(out[k].center.x) ||
            !isfinite(out[k].center.y) || !isfinite(out[k].center.z)) {
            s = dr_error_set(err, DR_ERR_INVALID,
                             "%s: droplet %zu came out with radius %g (cell volumes or values "
                             "out of range)", f->source, k, out[k].radius);
            goto done;
        }
    st.droplets = m;
    *droplets = out;
    *count = m;
    out = NULL;
done:
    free(parent);
    free(size_or_id);
    free(touched);
    free(buf);
    free(comps);
    free(out);
    if (stats)
        *stats = st;
    return s;
}
