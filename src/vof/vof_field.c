/* vof_field.c — the field and its grid: memory budget, cell geometry, the
 * interior faces, regular grids built from an array, info. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "vof_internal.h"

dr_status vof_reserve(vof_budget *b, size_t count, size_t size, const char *what)
{
    size_t left = b->limit > b->used ? b->limit - b->used : 0;
    if (size && count > left / size)
        return dr_error_set(b->err, DR_ERR_NOMEM,
                            "%s: %zu %s need %.0f bytes, more than the %zu bytes left of the "
                            "memory limit (%zu bytes, max_memory_bytes)",
                            b->name, count, what, (double)count * (double)size, left, b->limit);
    b->used += count * size;
    return DR_OK;
}

void *vof_alloc(vof_budget *b, size_t count, size_t size, const char *what)
{
    if (vof_reserve(b, count, size, what))
        return NULL;
    b->used -= count * size;
    void *p = malloc(count * size != 0 ? count * size : 1);
    if (!p) {
        dr_error_set(b->err, DR_ERR_NOMEM, "%s: out of memory for %zu %s", b->name, count, what);
        return NULL;
    }
    b->used += count * size;
    return p;
}

void *vof_calloc(vof_budget *b, size_t count, size_t size, const char *what)
{
    void *p = vof_alloc(b, count, size, what);
    if (p)
        memset(p, 0, count * size);
    return p;
}

void vof_release(vof_budget *b, size_t count, size_t size)
{
    size_t n = count * size;
    b->used = b->used > n ? b->used - n : 0;
}

char *vof_strdup(const char *s)
{
    size_t n = strlen(s ? s : "") + 1;
    char *c = malloc(n);
    if (c)
        memcpy(c, s ? s : "", n);
    return c;
}

dr_vof_field *vof_field_new(const char *source, const char *field_name, const char *time,
                            dr_error *err)
{
    dr_vof_field *f = calloc(1, sizeof *f);
    if (f) {
        f->source = vof_strdup(source);
        f->field_name = vof_strdup(field_name);
        f->time = vof_strdup(time);
    }
    if (!f || !f->source || !f->field_name || !f->time) {
        dr_vof_field_destroy(f);
        dr_error_set(err, DR_ERR_NOMEM, "%s: out of memory", source);
        return NULL;
    }
    return f;
}

void dr_vof_field_destroy(dr_vof_field *f)
{
    if (!f)
        return;
    free(f->alpha);
    for (int a = 0; a < 3; a++)
        free(f->coords[a]);
    free(f->centre);
    free(f->volume);
    free(f->pairs);
    free(f->source);
    free(f->field_name);
    free(f->time);
    free(f);
}

void vof_cell_geometry(const dr_vof_field *f, size_t i, double c[3], double *volume)
{
    if (f->kind == VOF_POLYHEDRAL) {
        c[0] = f->centre[3 * i];
        c[1] = f->centre[3 * i + 1];
        c[2] = f->centre[3 * i + 2];
        *volume = f->volume[i];
        return;
    }
    size_t ijk[3] = {i % f->dims[0], (i / f->dims[0]) % f->dims[1],
                     i / (f->dims[0] * f->dims[1])};
    double v = 1.0;
    for (int a = 0; a < 3; a++) {
        double lo = f->coords[a][ijk[a]], hi = f->coords[a][ijk[a] + 1];
        c[a] = 0.5 * (lo + hi);
        v *= hi - lo;
    }
    *volume = v;
}

dr_status vof_check_alpha(const dr_vof_field *f, const char *where, dr_error *err)
{
    for (size_t i = 0; i < f->n; i++)
        if (!isfinite(f->alpha[i]))
            return dr_error_set(err, DR_ERR_INVALID,
                                "%s: value %zu of field \"%s\" is not finite (%g)", where, i,
                                f->field_name, f->alpha[i]);
    return DR_OK;
}

/* Regular grids: the cursor walks axis a (0..2) over cells; pair (c, c+stride). */
size_t vof_pairs_next(const dr_vof_field *f, size_t *cursor, uint32_t *buf, size_t cap)
{
    size_t k = 0;
    if (f->kind == VOF_POLYHEDRAL) {
        while (k < cap && *cursor < f->pair_count) {
            buf[2 * k] = f->pairs[2 * *cursor];
            buf[2 * k + 1] = f->pairs[2 * *cursor + 1];
            k++;
            ++*cursor;
        }
        return k;
    }
    size_t nx = f->dims[0], ny = f->dims[1], n = f->n;
    size_t stride[3] = {1, nx, nx * ny};
    while (k < cap && *cursor < 3 * n) {
        size_t a = *cursor / n, c = *cursor % n;
        ++*cursor;
        size_t ijk = a == 0 ? c % nx : a == 1 ? (c / nx) % ny : c / (nx * ny);
        if (ijk + 1 >= f->dims[a])
            continue;
        buf[2 * k] = (uint32_t)c;
        buf[2 * k + 1] = (uint32_t)(c + stride[a]);
        k++;
    }
    return k;
}

void vof_face_geometry(const double *pts, const uint32_t *ids, size_t n, double centre[3],
                       double area[3])
{
    const double *p0 = pts + 3 * (size_t)ids[0];
    if (n == 3) {
        const double *p1 = pts + 3 * (size_t)ids[1], *p2 = pts + 3 * (size_t)ids[2];
        double u[3], v[3];
        for (int a = 0; a < 3; a++) {
            centre[a] = (p0[a] + p1[a] + p2[a]) / 3.0;
            u[a] = p1[a] - p0[a];
            v[a] = p2[a] - p0[a];
        }
        area[0] = 0.5 * (u[1] * v[2] - u[2] * v[1]);
        area[1] = 0.5 * (u[2] * v[0] - u[0] * v[2]);
        area[2] = 0.5 * (u[0] * v[1] - u[1] * v[0]);
        return;
    }
    double avg[3] = {0, 0, 0};
    for (size_t k = 0; k < n; k++)
        for (int a = 0; a < 3; a++)
            avg[a] += pts[3 * (size_t)ids[k] + (size_t)a];
    for (int a = 0; a < 3; a++)
        avg[a] /= (double)n;
    double sum_n[3] = {0, 0, 0}, sum_a = 0.0, sum_ac[3] = {0, 0, 0};
    for (size_t k = 0; k < n; k++) {
        const double *p = pts + 3 * (size_t)ids[k], *q = pts + 3 * (size_t)ids[(k + 1) % n];
        double u[3], v[3], nn[3];
        for (int a = 0; a < 3; a++) {
            u[a] = q[a] - p[a];
            v[a] = avg[a] - p[a];
        }
        nn[0] = u[1] * v[2] - u[2] * v[1];
        nn[1] = u[2] * v[0] - u[0] * v[2];
        nn[2] = u[0] * v[1] - u[1] * v[0];
        double mag = sqrt(nn[0] * nn[0] + nn[1] * nn[1] + nn[2] * nn[2]);
        for (int a = 0; a < 3; a++) {
            sum_n[a] += nn[a];
            sum_ac[a] += mag * (p[a] + q[a] + avg[a]);
        }
        sum_a += mag;
    }
    for (int a = 0; a < 3; a++) {
        centre[a] = sum_a > 1e-300 ? sum_ac[a] / (3.0 * sum_a) : avg[a];
        area[a] = 0.5 * sum_n[a];
    }
}

int vof_pick_array(const char *name, const char *const *names, size_t n, const char *wanted,
                   dr_error *err)
{
    const char *want = wanted ? wanted : DR_VOF_DEFAULT_FIELD;
    for (size_t i = 0; i < n; i++)
        if (strcmp(names[i], want) == 0)
            return (int)i;
    int found = -1, many = 0;
    if (!wanted)
        for (size_t i = 0; i < n; i++)
            if (strncmp(names[i], "alpha", 5) == 0) {
                many += found >= 0;
                found = (int)i;
            }
    if (found >= 0 && !many)
        return found;
    char list[512] = "";
    size_t used = 0;
    for (size_t i = 0; i < n && used + 1 < sizeof list; i++) {
        int w = snprintf(list + used, sizeof list - used, "%s\"%s\"", i ? ", " : "", names[i]);
        if (w < 0)
            break;
        used += (size_t)w;
    }
    if (used >= sizeof list)
        used = sizeof list - 1;
    dr_error_set(err, DR_ERR_INVALID,
                 "%s: no cell field \"%s\"%s (cell fields: %s)", name, want,
                 many ? " and more than one named alpha*" : "", n ? list : "none");
    return -1;
}

dr_status dr_vof_field_create_grid(const dr_vof_grid_desc *d, dr_vof_field **out, dr_error *err)
{
    if (!out)
        return dr_error_set(err, DR_ERR_INVALID, "dr_vof_field_create_grid: out is NULL");
    *out = NULL;
    if (!d || !d->alpha)
        return dr_error_set(err, DR_ERR_INVALID, "dr_vof_field_create_grid: no alpha values");
    size_t dims[3] = {d->nx, d->ny, d->nz};
    double sp[3] = {d->spacing.x, d->spacing.y, d->spacing.z};
    double org[3] = {d->origin.x, d->origin.y, d->origin.z};
    size_t n = 1;
    for (int a = 0; a < 3; a++) {
        if (dims[a] == 0)
            return dr_error_set(err, DR_ERR_INVALID,
                                "dr_vof_field_create_grid: %c has no cells", "xyz"[a]);
        if (!(sp[a] > 0.0) || !isfinite(sp[a]) || !isfinite(org[a]))
            return dr_error_set(err, DR_ERR_INVALID,
                                "dr_vof_field_create_grid: spacing must be finite and > 0, "
                                "origin finite (axis %c)", "xyz"[a]);
        if (n > DR_VOF_DEFAULT_MAX_CELLS / dims[a])
            return dr_error_set(err, DR_ERR_NOMEM,
                                "dr_vof_field_create_grid: more than %zu cells",
                                DR_VOF_DEFAULT_MAX_CELLS);
        n *= dims[a];
    }
    dr_vof_field *f = vof_field_new("<grid>", d->field_name ? d->field_name : "alpha", "", err);
    if (!f)
        return DR_ERR_NOMEM;
    vof_budget b = {d->max_memory_bytes ? d->max_memory_bytes : DR_VOF_DEFAULT_MAX_MEMORY, 0,
                    "<grid>", err};
    f->kind = VOF_REGULAR;
    f->n = n;
    if (!(f->alpha = vof_alloc(&b, n, sizeof(double), "cell values"))) {
        dr_vof_field_destroy(f);
        return DR_ERR_NOMEM;
    }
    memcpy(f->alpha, d->alpha, n * sizeof(double));
    for (int a = 0; a < 3; a++) {
        f->dims[a] = dims[a];
        if (!(f->coords[a] = vof_alloc(&b, dims[a] + 1, sizeof(double), "coordinates"))) {
            dr_vof_field_destroy(f);
            return DR_ERR_NOMEM;
        }
        for (size_t k = 0; k <= dims[a]; k++)
            f->coords[a][k] = org[a] + (double)k * sp[a];
    }
    f->bytes = b.used;
    dr_status s = vof_check_alpha(f, "<grid>", err);
    if (s) {
        dr_vof_field_destroy(f);
        return s;
    }
    *out = f;
    return DR_OK;
}

void dr_vof_field_get_info(const dr_vof_field *f, dr_vof_field_info *out)
{
    memset(out, 0, sizeof *out);
    if (!f)
        return;
    static const char *const kinds[] = {"regular", "rectilinear", "polyhedral"};
    out->source = f->source;
    out->field_name = f->field_name;
    out->time = f->time;
    out->grid_kind = kinds[f->kind];
    out->cell_count = f->n;
    out->memory_bytes = f->bytes;
    if (f->kind == VOF_POLYHEDRAL) {
        out->face_pair_count = f->pair_count;
    } else {
        size_t nx = f->dims[0], ny = f->dims[1], nz = f->dims[2];
        out->face_pair_count = (nx - 1) * ny * nz + nx * (ny - 1) * nz + nx * ny * (nz - 1);
    }
    double lo[3] = {HUGE_VAL, HUGE_VAL, HUGE_VAL}, hi[3] = {-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
    out->alpha_min = HUGE_VAL;
    out->alpha_max = -HUGE_VAL;
    for (size_t i = 0; i < f->n; i++) {
        double c[3], v;
        vof_cell_geometry(f, i, c, &v);
        for (int a = 0; a < 3; a++) {
            lo[a] = c[a] < lo[a] ? c[a] : lo[a];
            hi[a] = c[a] > hi[a] ? c[a] : hi[a];
        }
        double al = f->alpha[i];
        out->alpha_min = al < out->alpha_min ? al : out->alpha_min;
        out->alpha_max = al > out->alpha_max ? al : out->alpha_max;
        out->total_volume += v;
        out->liquid_volume += al * v;
    }
    out->bounds_min = (dr_vec3){lo[0], lo[1], lo[2]};
    out->bounds_max = (dr_vec3){hi[0], hi[1], hi[2]};
}

dr_status dr_vof_field_cell(const dr_vof_field *f, size_t i, dr_vec3 *centre, double *volume,
                            double *alpha, dr_error *err)
{
    if (!f || i >= f->n)
        return dr_error_set(err, DR_ERR_INVALID, "dr_vof_field_cell: cell %zu out of range", i);
    double c[3], v;
    vof_cell_geometry(f, i, c, &v);
    if (centre)
        *centre = (dr_vec3){c[0], c[1], c[2]};
    if (volume)
        *volume = v;
    if (alpha)
        *alpha = f->alpha[i];
    return DR_OK;
}
