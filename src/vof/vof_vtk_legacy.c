/* vof_vtk_legacy.c — VTK legacy files (.vtk), ASCII and BINARY (big-endian),
 * as foamToVTK -legacy and VTK's own writers produce them: datasets
 * STRUCTURED_POINTS, RECTILINEAR_GRID and UNSTRUCTURED_GRID (old CELLS
 * layout with polyhedra inline, and the 5.1 OFFSETS/CONNECTIVITY layout);
 * cell arrays from SCALARS or FIELD blocks. The file is read once to find
 * the arrays (their data skipped, vof_vtk_legacy_parse.c), then the chosen
 * array is read; here the dataset becomes the field. */
#include <math.h>
#include <stdlib.h>

#include "vof_vtk_legacy.h"

/* The unstructured connectivity in the XML layout (see vof_vtk_cells). */
static dr_status build_unstructured(lg_reader *r, lg_file *L, dr_vof_field *f)
{
    if (!L->points || !L->cells_raw || !L->types)
        return lg_fail(r, r->t.size, "UNSTRUCTURED_GRID needs POINTS, CELLS and CELL_TYPES");
    size_t n = L->cells_n;
    if (L->types_n != n)
        return lg_fail(r, r->t.size, "CELL_TYPES has %zu entries, CELLS %zu", L->types_n, n);
    if (n == 0 || n > DR_VOF_DEFAULT_MAX_CELLS)
        return lg_fail(r, r->t.size, "%zu cells (1 to %zu)", n, DR_VOF_DEFAULT_MAX_CELLS);
    int64_t *offsets = vof_alloc(r->b, n, sizeof *offsets, "cell offsets");
    uint8_t *types = vof_alloc(r->b, n, 1, "cell types");
    int64_t *poly_off = vof_alloc(r->b, n, sizeof *poly_off, "polyhedron offsets");
    int64_t *conn = vof_alloc(r->b, L->cells_size, sizeof *conn, "connectivity");
    int64_t *poly = vof_alloc(r->b, L->cells_size, sizeof *poly, "polyhedron faces");
    dr_status s = DR_OK;
    if (!offsets || !types || !poly_off || !conn || !poly) {
        s = DR_ERR_NOMEM;
        goto done;
    }
    size_t nc = 0, np = 0, p = 0;
    int any_poly = 0;
    for (size_t i = 0; i < n; i++) {
        int64_t t = L->types[i];
        if (t < 0 || t > 255) {
            s = lg_fail(r, r->t.size, "cell %zu: type %lld out of range", i, (long long)t);
            goto done;
        }
        types[i] = (uint8_t)t;
        size_t begin, end;
        if (L->offsets51) {
            int64_t b0 = L->offsets51[i], b1 = L->offsets51[i + 1];
            if (b0 < 0 || b1 < b0 || (uint64_t)b1 > L->cells_size) {
                s = lg_fail(r, r->t.size, "OFFSETS %zu: out of order or past CONNECTIVITY", i);
                goto done;
            }
            begin = (size_t)b0;
            end = (size_t)b1;
        } else {
            if (p >= L->cells_size || L->cells_raw[p] < 0 ||
                (uint64_t)L->cells_raw[p] > L->cells_size - p - 1) {
                s = lg_fail(r, r->t.size, "CELLS: cell %zu's point count runs past the %zu values",
                            i, L->cells_size);
                goto done;
            }
            begin = p + 1;
            end = begin + (size_t)L->cells_raw[p];
            p = end;
        }
        poly_off[i] = -1;
        if (t == 42 && !L->offsets51) {
            for (size_t k = begin; k < end; k++)
                poly[np++] = L->cells_raw[k];
            poly_off[i] = (int64_t)np;
            any_poly = 1;
        } else {
            for (size_t k = begin; k < end; k++)
                conn[nc++] = L->cells_raw[k];
        }
        offsets[i] = (int64_t)nc;
    }
    if (!L->offsets51 && p != L->cells_size) {
        s = lg_fail(r, r->t.size, "CELLS declares %zu values, the cells use %zu", L->cells_size, p);
        goto done;
    }
    vof_vtk_cells c = {L->n_points, L->points, n, conn, nc, offsets, types,
                       any_poly ? poly : NULL, np, any_poly ? poly_off : NULL};
    s = vof_build_vtk_cells(r->t.name, &c, r->b, f);
done:
    free(offsets);
    free(types);
    free(poly_off);
    free(conn);
    free(poly);
    return s;
}

/* STRUCTURED_POINTS and RECTILINEAR_GRID: the grid's cells and node
 * coordinates. */
static dr_status build_grid(lg_reader *r, lg_file *L, dr_vof_field *f)
{
    const char *name = r->t.name;
    size_t size = r->t.size;
    if (!L->has_dims)
        return lg_fail(r, size, "the dataset has no DIMENSIONS");
    size_t cells = 1;
    for (int ax = 0; ax < 3; ax++) {
        if (L->dims[ax] < 2)
            return dr_error_set(r->b->err, DR_ERR_UNSUPPORTED,
                                "%s: DIMENSIONS has %zu point(s) along %c: a 2-D grid has no "
                                "cell volumes", name, L->dims[ax], "xyz"[ax]);
        f->dims[ax] = L->dims[ax] - 1;
        /* Checked per axis: three counts up to 2^24 overflow a product. */
        if (cells > DR_VOF_DEFAULT_MAX_CELLS / f->dims[ax])
            return lg_fail(r, 0, "more than %zu cells (DIMENSIONS %zu %zu %zu)",
                           DR_VOF_DEFAULT_MAX_CELLS, L->dims[0], L->dims[1], L->dims[2]);
        cells *= f->dims[ax];
    }
    f->kind = L->dataset == LG_STRUCTURED_POINTS ? VOF_REGULAR : VOF_RECTILINEAR;
    f->n = cells;
    for (int ax = 0; ax < 3; ax++) {
        if (L->dataset == LG_RECTILINEAR_GRID) {
            if (!L->coords[ax] || L->coord_n[ax] != L->dims[ax])
                return lg_fail(r, size, "%c_COORDINATES: %zu values for %zu points", "XYZ"[ax],
                               L->coord_n[ax], L->dims[ax]);
            for (size_t k = 0; k < L->coord_n[ax]; k++)
                if (!isfinite(L->coords[ax][k]) ||
                    (k && !(L->coords[ax][k] > L->coords[ax][k - 1])))
                    return lg_fail(r, size, "%c_COORDINATES must be finite and increasing "
                                            "(value %zu)", "XYZ"[ax], k);
            f->coords[ax] = L->coords[ax];
            L->coords[ax] = NULL;
        } else {
            if (!(f->coords[ax] = vof_alloc(r->b, L->dims[ax], sizeof(double), "coordinates")))
                return DR_ERR_NOMEM;
            for (size_t k = 0; k < L->dims[ax]; k++)
                f->coords[ax][k] = L->origin[ax] + (double)k * L->spacing[ax];
        }
    }
    return DR_OK;
}

dr_status vof_read_vtk_legacy(const char *name, const unsigned char *bytes, size_t size,
                              const dr_vof_read_desc *desc, vof_budget *b, dr_vof_field **out)
{
    lg_reader r = {.binary = 0, .b = b};
    vof_text_init(&r.t, name, bytes, size, b->err);
    lg_file *L = calloc(1, sizeof *L);
    if (!L)
        return dr_error_set(b->err, DR_ERR_NOMEM, "%s: out of memory", name);
    dr_vof_field *f = NULL;
    dr_status s = lg_parse(&r, L);
    if (s)
        goto done;
    if (!L->has_cell_data || L->array_count == 0) {
        s = dr_error_set(b->err, DR_ERR_INVALID, "%s: no CELL_DATA arrays (a VoF field is a cell "
                                                 "field; POINT_DATA is not used)", name);
        goto done;
    }
    const char *names[LG_MAX_ARRAYS];
    for (size_t i = 0; i < L->array_count; i++)
        names[i] = L->arrays[i].name;
    int pick = vof_pick_array(name, names, L->array_count, desc->field, b->err);
    if (pick < 0) {
        s = DR_ERR_INVALID;
        goto done;
    }
    lg_cell_array *a = &L->arrays[pick];
    if (a->comps != 1) {
        s = dr_error_set(b->err, DR_ERR_INVALID, "%s: cell array \"%s\" has %zu components (a "
                                                 "volume fraction has 1)", name, a->name, a->comps);
        goto done;
    }
    if (!(f = vof_field_new(name, a->name, "", b->err))) {
        s = DR_ERR_NOMEM;
        goto done;
    }
    if ((s = L->dataset == LG_UNSTRUCTURED_GRID ? build_unstructured(&r, L, f)
                                                : build_grid(&r, L, f)))
        goto done;
    size_t cells = f->n;
    size_t max_cells = desc->max_cells ? desc->max_cells : DR_VOF_DEFAULT_MAX_CELLS;
    if (cells > max_cells) {
        s = dr_error_set(b->err, DR_ERR_NOMEM, "%s: %zu cells exceed the limit of %zu (max_cells)",
                         name, cells, max_cells);
        goto done;
    }
    if (L->cell_data_n != cells) {
        s = dr_error_set(b->err, DR_ERR_INVALID,
                         "%s: CELL_DATA declares %zu values but the grid has %zu cells", name,
                         L->cell_data_n, cells);
        goto done;
    }
    r.t.pos = a->at;
    if ((s = lg_read_doubles(&r, a->name, a->type, cells, &f->alpha)))
        goto done;
    if ((s = vof_check_alpha(f, name, b->err)))
        goto done;
    f->bytes = b->used;
done:
    lg_file_free(L);
    free(L);
    if (s) {
        dr_vof_field_destroy(f);
        return s;
    }
    *out = f;
    return DR_OK;
}
