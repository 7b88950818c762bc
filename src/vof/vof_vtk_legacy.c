/* vof_vtk_legacy.c — VTK legacy files (.vtk), ASCII and BINARY (big-endian),
 * as foamToVTK -legacy and VTK's own writers produce them: datasets
 * STRUCTURED_POINTS, RECTILINEAR_GRID and UNSTRUCTURED_GRID (old CELLS
 * layout with polyhedra inline, and the 5.1 OFFSETS/CONNECTIVITY layout);
 * cell arrays from SCALARS or FIELD blocks. The file is read once to find
 * the arrays (their data skipped), then the chosen array is read. */
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "vof_internal.h"

enum { MAX_ARRAYS = 256 };

typedef struct lg {
    const char *name;
    const unsigned char *d;
    size_t size, pos;
    int binary;
    vof_budget *b;
} lg;

static dr_status lg_fail(lg *r, size_t at, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    dr_status st = vof_fail_at(r->b->err, r->name, r->d, r->size, at, fmt, ap);
    va_end(ap);
    return st;
}

static void skip_blank(lg *r)
{
    while (r->pos < r->size && isspace(r->d[r->pos]))
        r->pos++;
}

/* The next blank-separated word (cut to cap - 1). 0 at the end. */
static size_t word(lg *r, char *buf, size_t cap)
{
    skip_blank(r);
    size_t n = 0;
    while (r->pos < r->size && !isspace(r->d[r->pos]) && r->d[r->pos] != '\0') {
        if (n + 1 < cap)
            buf[n++] = (char)r->d[r->pos];
        r->pos++;
    }
    buf[n] = '\0';
    return n;
}

static int count_word(lg *r, size_t *out)
{
    char w[32];
    size_t at = r->pos;
    if (!word(r, w, sizeof w) || !isdigit((unsigned char)w[0])) {
        r->pos = at;
        return 0;
    }
    char *end;
    errno = 0;
    unsigned long long v = strtoull(w, &end, 10);
    if (*end || errno)
        return 0;
    *out = (size_t)v;
    return 1;
}

/* Binary data starts after the newline that ends the keyword line. */
static void to_next_line(lg *r)
{
    while (r->pos < r->size && r->d[r->pos] != '\n')
        r->pos++;
    if (r->pos < r->size)
        r->pos++;
}

static int type_size(const char *t)
{
    static const struct {
        const char *name;
        int size;
    } ts[] = {{"unsigned_char", 1}, {"char", 1},   {"unsigned_short", 2}, {"short", 2},
              {"unsigned_int", 4},  {"int", 4},    {"unsigned_long", 8},  {"long", 8},
              {"float", 4},         {"double", 8}, {"vtktypeint64", 8},   {"vtktypeuint64", 8},
              {"vtkIdType", 8},     {"vtktypeint32", 4}, {"vtktypeuint32", 4}};
    for (size_t i = 0; i < sizeof ts / sizeof ts[0]; i++)
        if (strcasecmp(ts[i].name, t) == 0)
            return ts[i].size;
    return 0;
}

static double load_be(const unsigned char *p, const char *type, int size)
{
    uint64_t u = 0;
    for (int k = 0; k < size; k++)
        u = u << 8 | p[k];
    int is_unsigned = strncasecmp(type, "unsigned", 8) == 0 || strcasecmp(type, "vtktypeuint64") == 0 ||
                      strcasecmp(type, "vtktypeuint32") == 0;
    if (strcasecmp(type, "float") == 0) {
        uint32_t v = (uint32_t)u;
        float x;
        memcpy(&x, &v, 4);
        return (double)x;
    }
    if (strcasecmp(type, "double") == 0) {
        double x;
        memcpy(&x, &u, 8);
        return x;
    }
    if (is_unsigned)
        return (double)u;
    int shift = 64 - 8 * size;
    return (double)((int64_t)(u << shift) >> shift);
}

/* Reads (out != NULL) or skips count values of type; ASCII values must be
 * numbers. The count is checked against the bytes left first. */
static dr_status values(lg *r, const char *what, const char *type, size_t count, double *out)
{
    int size = type_size(type);
    if (!size)
        return lg_fail(r, r->pos, "%s: data type \"%s\" is not supported", what, type);
    if (r->binary) {
        to_next_line(r);
        size_t left = r->size - r->pos;
        if (count > left / (size_t)size)
            return lg_fail(r, r->pos, "%s: %zu values of %d bytes declared, only %zu bytes left",
                           what, count, size, left);
        if (out)
            for (size_t i = 0; i < count; i++)
                out[i] = load_be(r->d + r->pos + i * (size_t)size, type, size);
        r->pos += count * (size_t)size;
        return DR_OK;
    }
    size_t left = r->size - r->pos;
    if (count > left / 2 + 1)
        return lg_fail(r, r->pos, "%s: %zu values declared, but the %zu bytes left can hold at "
                                  "most %zu", what, count, left, left / 2 + 1);
    for (size_t i = 0; i < count; i++) {
        skip_blank(r);
        const char *s = (const char *)r->d + r->pos;
        char *end;
        double v = strtod(s, &end);
        if (end == s || (size_t)(end - (const char *)r->d) > r->size)
            return lg_fail(r, r->pos, "%s: value %zu of %zu: expected a number", what, i, count);
        r->pos = (size_t)(end - (const char *)r->d);
        if (out)
            out[i] = v;
    }
    return DR_OK;
}

static dr_status read_doubles(lg *r, const char *what, const char *type, size_t count,
                              double **out)
{
    *out = NULL;
    size_t left = r->size - r->pos;
    if (count > left) /* every value takes at least one byte: checked before allocating */
        return lg_fail(r, r->pos, "%s: %zu values declared, only %zu bytes left", what, count, left);
    double *v = vof_alloc(r->b, count, sizeof *v, what);
    if (!v)
        return DR_ERR_NOMEM;
    dr_status s = values(r, what, type, count, v);
    if (s) {
        free(v);
        return s;
    }
    *out = v;
    return DR_OK;
}

static dr_status read_ints(lg *r, const char *what, const char *type, size_t count, int64_t **out)
{
    double *v;
    dr_status s = read_doubles(r, what, type, count, &v);
    if (s)
        return s;
    int64_t *iv = (int64_t *)(void *)v; /* same size: convert in place */
    for (size_t i = 0; i < count; i++) {
        double x = v[i];
        if (x != floor(x) || fabs(x) > 9.0e15) {
            free(v);
            return lg_fail(r, r->pos, "%s: value %zu (%g) is not an integer", what, i, x);
        }
        iv[i] = (int64_t)x;
    }
    *out = iv;
    return DR_OK;
}

typedef struct cell_array {
    char name[128];
    size_t comps, at;
    char type[64];
} cell_array;

typedef struct legacy {
    int dataset; /* 1 structured points, 2 rectilinear, 3 unstructured */
    size_t dims[3];
    int has_dims;
    double origin[3], spacing[3];
    double *coords[3];
    size_t coord_n[3];
    double *points;
    size_t n_points;
    int64_t *cells_raw; /* old layout, or the connectivity of the 5.1 layout */
    size_t cells_n, cells_size;
    int64_t *offsets51; /* 5.1 layout: cells_n + 1 offsets */
    int64_t *types;
    size_t types_n;
    size_t cell_data_n;
    int has_cell_data;
    cell_array arrays[MAX_ARRAYS];
    size_t array_count;
} legacy;

static void legacy_free(legacy *L)
{
    for (int a = 0; a < 3; a++)
        free(L->coords[a]);
    free(L->points);
    free(L->cells_raw);
    free(L->offsets51);
    free(L->types);
}

/* The attribute blocks after CELL_DATA / POINT_DATA. `cells`: remember
 * scalar arrays; otherwise skip. */
static dr_status attributes(lg *r, legacy *L, size_t n, int cells, char *kw, size_t kw_cap)
{
    char w1[128], w2[64], w3[64];
    for (;;) {
        size_t at = r->pos;
        if (!word(r, kw, kw_cap))
            return DR_OK;
        dr_status s = DR_OK;
        if (strcasecmp(kw, "SCALARS") == 0) {
            word(r, w1, sizeof w1);
            word(r, w2, sizeof w2);
            size_t comps = 1, save = r->pos;
            if (!count_word(r, &comps)) {
                r->pos = save;
                comps = 1;
            }
            save = r->pos;
            if (word(r, w3, sizeof w3) && strcasecmp(w3, "LOOKUP_TABLE") == 0)
                word(r, w3, sizeof w3);
            else
                r->pos = save;
            if (comps < 1 || comps > 16 || n > SIZE_MAX / 16)
                return lg_fail(r, at, "SCALARS %s: %zu components (1 to 16)", w1, comps);
            if (cells && L->array_count < MAX_ARRAYS) {
                cell_array *a = &L->arrays[L->array_count++];
                snprintf(a->name, sizeof a->name, "%s", w1);
                snprintf(a->type, sizeof a->type, "%s", w2);
                a->comps = comps;
                a->at = r->pos;
            }
            s = values(r, w1, w2, n * comps, NULL);
        } else if (strcasecmp(kw, "FIELD") == 0) {
            size_t k;
            word(r, w1, sizeof w1);
            if (!count_word(r, &k))
                return lg_fail(r, r->pos, "FIELD %s: expected the number of arrays", w1);
            for (size_t j = 0; j < k && !s; j++) {
                size_t comps, tuples, aat = r->pos;
                if (!word(r, w1, sizeof w1) || !count_word(r, &comps) || !count_word(r, &tuples) ||
                    !word(r, w2, sizeof w2))
                    return lg_fail(r, aat, "FIELD array %zu: expected NAME COMPONENTS TUPLES TYPE",
                                   j);
                if (comps < 1 || comps > 16 || tuples > SIZE_MAX / 16)
                    return lg_fail(r, aat, "FIELD array %s: %zu components (1 to 16)", w1, comps);
                if (tuples != n)
                    return lg_fail(r, aat, "FIELD array %s has %zu tuples, the %s data %zu", w1,
                                   tuples, cells ? "cell" : "point", n);
                if (cells && L->array_count < MAX_ARRAYS) {
                    cell_array *a = &L->arrays[L->array_count++];
                    snprintf(a->name, sizeof a->name, "%s", w1);
                    snprintf(a->type, sizeof a->type, "%s", w2);
                    a->comps = comps;
                    a->at = r->pos;
                }
                s = values(r, w1, w2, tuples * comps, NULL);
                /* VTK 5.1 writes METADATA blocks after arrays. */
                size_t save = r->pos;
                if (word(r, w3, sizeof w3) && strcasecmp(w3, "METADATA") == 0) {
                    while (r->pos < r->size) {
                        to_next_line(r);
                        if (r->pos < r->size && (r->d[r->pos] == '\n' || r->d[r->pos] == '\r'))
                            break;
                    }
                } else {
                    r->pos = save;
                }
            }
        } else if (strcasecmp(kw, "VECTORS") == 0 || strcasecmp(kw, "NORMALS") == 0) {
            word(r, w1, sizeof w1);
            word(r, w2, sizeof w2);
            s = values(r, w1, w2, 3 * n, NULL);
        } else if (strcasecmp(kw, "TENSORS") == 0 || strcasecmp(kw, "TENSORS6") == 0) {
            word(r, w1, sizeof w1);
            word(r, w2, sizeof w2);
            s = values(r, w1, w2, (kw[7] == '6' ? 6 : 9) * n, NULL);
        } else if (strcasecmp(kw, "TEXTURE_COORDINATES") == 0) {
            size_t dim;
            word(r, w1, sizeof w1);
            if (!count_word(r, &dim) || dim < 1 || dim > 3)
                return lg_fail(r, r->pos, "TEXTURE_COORDINATES %s: dimension 1 to 3", w1);
            word(r, w2, sizeof w2);
            s = values(r, w1, w2, dim * n, NULL);
        } else if (strcasecmp(kw, "COLOR_SCALARS") == 0) {
            size_t m;
            word(r, w1, sizeof w1);
            if (!count_word(r, &m) || m < 1 || m > 4)
                return lg_fail(r, r->pos, "COLOR_SCALARS %s: 1 to 4 values", w1);
            s = values(r, w1, r->binary ? "unsigned_char" : "float", m * n, NULL);
        } else if (strcasecmp(kw, "LOOKUP_TABLE") == 0) {
            size_t m;
            word(r, w1, sizeof w1);
            if (!count_word(r, &m))
                return lg_fail(r, r->pos, "LOOKUP_TABLE %s: expected its size", w1);
            if (m > SIZE_MAX / 4)
                return lg_fail(r, at, "LOOKUP_TABLE %s: size %zu too large", w1, m);
            s = values(r, w1, r->binary ? "unsigned_char" : "float", 4 * m, NULL);
        } else if (strcasecmp(kw, "METADATA") == 0) {
            while (r->pos < r->size) {
                to_next_line(r);
                if (r->pos < r->size && (r->d[r->pos] == '\n' || r->d[r->pos] == '\r'))
                    break;
            }
        } else {
            r->pos = at; /* CELL_DATA / POINT_DATA: back to the caller */
            return DR_OK;
        }
        if (s)
            return s;
    }
}

static dr_status parse(lg *r, legacy *L)
{
    char kw[64], w[64];
    /* Line 1: "# vtk DataFile Version x.y"; line 2: title; line 3: format. */
    if (r->size < 22 || strncmp((const char *)r->d, "# vtk DataFile Version", 22) != 0)
        return lg_fail(r, 0, "not a VTK legacy file (it must start with \"# vtk DataFile "
                             "Version\")");
    to_next_line(r);
    to_next_line(r);
    size_t at = r->pos;
    word(r, w, sizeof w);
    if (strcasecmp(w, "BINARY") == 0)
        r->binary = 1;
    else if (strcasecmp(w, "ASCII") != 0)
        return lg_fail(r, at, "line 3 must be ASCII or BINARY, got \"%s\"", w);
    at = r->pos;
    if (!word(r, kw, sizeof kw) || strcasecmp(kw, "DATASET") != 0)
        return lg_fail(r, at, "expected DATASET");
    word(r, w, sizeof w);
    if (strcasecmp(w, "STRUCTURED_POINTS") == 0)
        L->dataset = 1;
    else if (strcasecmp(w, "RECTILINEAR_GRID") == 0)
        L->dataset = 2;
    else if (strcasecmp(w, "UNSTRUCTURED_GRID") == 0)
        L->dataset = 3;
    else
        return dr_error_set(r->b->err, DR_ERR_UNSUPPORTED,
                            "%s: DATASET %s is not supported (STRUCTURED_POINTS, "
                            "RECTILINEAR_GRID, UNSTRUCTURED_GRID are)", r->name, w);
    L->spacing[0] = L->spacing[1] = L->spacing[2] = 1.0;
    for (;;) {
        at = r->pos;
        if (!word(r, kw, sizeof kw))
            return DR_OK;
        dr_status s = DR_OK;
        size_t n;
        if (strcasecmp(kw, "DIMENSIONS") == 0) {
            for (int a = 0; a < 3; a++)
                if (!count_word(r, &L->dims[a]) || L->dims[a] < 1 || L->dims[a] > (1u << 24))
                    return lg_fail(r, at, "DIMENSIONS: expected three point counts in [1, 2^24]");
            L->has_dims = 1;
        } else if (strcasecmp(kw, "ORIGIN") == 0 || strcasecmp(kw, "SPACING") == 0 ||
                   strcasecmp(kw, "ASPECT_RATIO") == 0) {
            double *dst = kw[0] == 'O' || kw[0] == 'o' ? L->origin : L->spacing;
            int was = r->binary;
            r->binary = 0; /* these are text even in binary files */
            s = values(r, kw, "double", 3, dst);
            r->binary = was;
            for (int a = 0; a < 3 && !s; a++)
                if (!isfinite(dst[a]) || (dst == L->spacing && !(dst[a] > 0.0)))
                    return lg_fail(r, at, "%s: values must be finite%s", kw,
                                   dst == L->spacing ? " and > 0" : "");
        } else if (strcasecmp(kw, "X_COORDINATES") == 0 || strcasecmp(kw, "Y_COORDINATES") == 0 ||
                   strcasecmp(kw, "Z_COORDINATES") == 0) {
            int a = toupper((unsigned char)kw[0]) - 'X';
            if (!count_word(r, &n) || !word(r, w, sizeof w))
                return lg_fail(r, at, "%s: expected COUNT TYPE", kw);
            free(L->coords[a]);
            L->coords[a] = NULL;
            L->coord_n[a] = n;
            s = read_doubles(r, kw, w, n, &L->coords[a]);
        } else if (strcasecmp(kw, "POINTS") == 0) {
            if (!count_word(r, &n) || !word(r, w, sizeof w) || n > SIZE_MAX / 3)
                return lg_fail(r, at, "POINTS: expected COUNT TYPE");
            free(L->points);
            L->points = NULL;
            L->n_points = n;
            s = read_doubles(r, "POINTS", w, 3 * n, &L->points);
        } else if (strcasecmp(kw, "CELLS") == 0) {
            size_t m;
            if (!count_word(r, &n) || !count_word(r, &m))
                return lg_fail(r, at, "CELLS: expected COUNT SIZE");
            size_t save = r->pos;
            word(r, w, sizeof w);
            free(L->cells_raw);
            L->cells_raw = NULL;
            if (strcasecmp(w, "OFFSETS") == 0) {
                /* 5.1: CELLS n+1 m, OFFSETS type (n+1 values), CONNECTIVITY type (m values). */
                if (n == 0)
                    return lg_fail(r, at, "CELLS: the 5.1 layout needs at least one offset");
                word(r, w, sizeof w);
                if ((s = read_ints(r, "OFFSETS", w, n, &L->offsets51)))
                    return s;
                size_t cat = r->pos;
                if (!word(r, kw, sizeof kw) || strcasecmp(kw, "CONNECTIVITY") != 0)
                    return lg_fail(r, cat, "expected CONNECTIVITY after OFFSETS");
                word(r, w, sizeof w);
                L->cells_n = n - 1;
                L->cells_size = m;
                s = read_ints(r, "CONNECTIVITY", w, m, &L->cells_raw);
            } else {
                r->pos = save;
                L->cells_n = n;
                L->cells_size = m;
                s = read_ints(r, "CELLS", "int", m, &L->cells_raw);
            }
        } else if (strcasecmp(kw, "CELL_TYPES") == 0) {
            if (!count_word(r, &n))
                return lg_fail(r, at, "CELL_TYPES: expected COUNT");
            free(L->types);
            L->types = NULL;
            L->types_n = n;
            s = read_ints(r, "CELL_TYPES", "int", n, &L->types);
        } else if (strcasecmp(kw, "FIELD") == 0) {
            /* Dataset field data (TimeValue...): skipped. */
            size_t k;
            word(r, w, sizeof w);
            if (!count_word(r, &k))
                return lg_fail(r, at, "FIELD: expected the number of arrays");
            for (size_t j = 0; j < k && !s; j++) {
                size_t comps, tuples;
                char name[128];
                size_t aat = r->pos;
                if (!word(r, name, sizeof name) || !count_word(r, &comps) ||
                    !count_word(r, &tuples) || !word(r, w, sizeof w) || comps > 64 ||
                    tuples > SIZE_MAX / 64)
                    return lg_fail(r, aat, "FIELD array %zu: expected NAME COMPONENTS TUPLES TYPE", j);
                s = values(r, name, w, comps * tuples, NULL);
            }
        } else if (strcasecmp(kw, "CELL_DATA") == 0 || strcasecmp(kw, "POINT_DATA") == 0) {
            int cells = toupper((unsigned char)kw[0]) == 'C';
            if (!count_word(r, &n))
                return lg_fail(r, at, "%s: expected COUNT", kw);
            if (cells) {
                L->cell_data_n = n;
                L->has_cell_data = 1;
            }
            s = attributes(r, L, n, cells, kw, sizeof kw);
        } else {
            return lg_fail(r, at, "unknown keyword \"%s\"", kw);
        }
        if (s)
            return s;
    }
}

/* The unstructured connectivity in the XML layout (see vof_vtk_cells). */
static dr_status build_unstructured(lg *r, legacy *L, dr_vof_field *f)
{
    if (!L->points || !L->cells_raw || !L->types)
        return lg_fail(r, r->size, "UNSTRUCTURED_GRID needs POINTS, CELLS and CELL_TYPES");
    size_t n = L->cells_n;
    if (L->types_n != n)
        return lg_fail(r, r->size, "CELL_TYPES has %zu entries, CELLS %zu", L->types_n, n);
    if (n == 0 || n > DR_VOF_DEFAULT_MAX_CELLS)
        return lg_fail(r, r->size, "%zu cells (1 to %zu)", n, DR_VOF_DEFAULT_MAX_CELLS);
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
            s = lg_fail(r, r->size, "cell %zu: type %lld out of range", i, (long long)t);
            goto done;
        }
        types[i] = (uint8_t)t;
        size_t begin, end;
        if (L->offsets51) {
            int64_t b0 = L->offsets51[i], b1 = L->offsets51[i + 1];
            if (b0 < 0 || b1 < b0 || (uint64_t)b1 > L->cells_size) {
                s = lg_fail(r, r->size, "OFFSETS %zu: out of order or past CONNECTIVITY", i);
                goto done;
            }
            begin = (size_t)b0;
            end = (size_t)b1;
        } else {
            if (p >= L->cells_size || L->cells_raw[p] < 0 ||
                (uint64_t)L->cells_raw[p] > L->cells_size - p - 1) {
                s = lg_fail(r, r->size, "CELLS: cell %zu's point count runs past the %zu values",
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
        s = lg_fail(r, r->size, "CELLS declares %zu values, the cells use %zu", L->cells_size, p);
        goto done;
    }
    vof_vtk_cells c = {L->n_points, L->points, n, conn, nc, offsets, types,
                       any_poly ? poly : NULL, np, any_poly ? poly_off : NULL};
    s = vof_build_vtk_cells(r->name, &c, r->b, f);
done:
    free(offsets);
    free(types);
    free(poly_off);
    free(conn);
    free(poly);
    return s;
}

dr_status vof_read_vtk_legacy(const char *name, const unsigned char *bytes, size_t size,
                              const dr_vof_read_desc *desc, vof_budget *b, dr_vof_field **out)
{
    lg r = {name, bytes, size, 0, 0, b};
    legacy *L = calloc(1, sizeof *L);
    if (!L)
        return dr_error_set(b->err, DR_ERR_NOMEM, "%s: out of memory", name);
    dr_vof_field *f = NULL;
    dr_status s = parse(&r, L);
    if (s)
        goto done;
    if (!L->has_cell_data || L->array_count == 0) {
        s = dr_error_set(b->err, DR_ERR_INVALID, "%s: no CELL_DATA arrays (a VoF field is a cell "
                                                 "field; POINT_DATA is not used)", name);
        goto done;
    }
    const char *names[MAX_ARRAYS];
    for (size_t i = 0; i < L->array_count; i++)
        names[i] = L->arrays[i].name;
    int pick = vof_pick_array(name, names, L->array_count, desc->field, b->err);
    if (pick < 0) {
        s = DR_ERR_INVALID;
        goto done;
    }
    cell_array *a = &L->arrays[pick];
    if (a->comps != 1) {
        s = dr_error_set(b->err, DR_ERR_INVALID, "%s: cell array \"%s\" has %zu components (a "
                                                 "volume fraction has 1)", name, a->name, a->comps);
        goto done;
    }
    if (!(f = vof_field_new(name, a->name, "", b->err))) {
        s = DR_ERR_NOMEM;
        goto done;
    }
    size_t cells = 0;
    if (L->dataset == 3) {
        if ((s = build_unstructured(&r, L, f)))
            goto done;
        cells = f->n;
    } else {
        if (!L->has_dims) {
            s = lg_fail(&r, size, "the dataset has no DIMENSIONS");
            goto done;
        }
        cells = 1;
        for (int ax = 0; ax < 3; ax++) {
            if (L->dims[ax] < 2) {
                s = dr_error_set(b->err, DR_ERR_UNSUPPORTED,
                                 "%s: DIMENSIONS has %zu point(s) along %c: a 2-D grid has no "
                                 "cell volumes", name, L->dims[ax], "xyz"[ax]);
                goto done;
            }
            f->dims[ax] = L->dims[ax] - 1;
            cells *= f->dims[ax];
        }
        if (cells > DR_VOF_DEFAULT_MAX_CELLS) {
            s = lg_fail(&r, 0, "%zu cells exceed the limit", cells);
            goto done;
        }
        f->kind = L->dataset == 1 ? VOF_REGULAR : VOF_RECTILINEAR;
        f->n = cells;
        for (int ax = 0; ax < 3; ax++) {
            if (L->dataset == 2) {
                if (!L->coords[ax] || L->coord_n[ax] != L->dims[ax]) {
                    s = lg_fail(&r, size, "%c_COORDINATES: %zu values for %zu points", "XYZ"[ax],
                                L->coord_n[ax], L->dims[ax]);
                    goto done;
                }
                for (size_t k = 0; k < L->coord_n[ax]; k++)
                    if (!isfinite(L->coords[ax][k]) || (k && !(L->coords[ax][k] > L->coords[ax][k - 1]))) {
                        s = lg_fail(&r, size, "%c_COORDINATES must be finite and increasing "
                                              "(value %zu)", "XYZ"[ax], k);
                        goto done;
                    }
                f->coords[ax] = L->coords[ax];
                L->coords[ax] = NULL;
            } else {
                if (!(f->coords[ax] = vof_alloc(b, L->dims[ax], sizeof(double), "coordinates"))) {
                    s = DR_ERR_NOMEM;
                    goto done;
                }
                for (size_t k = 0; k < L->dims[ax]; k++)
                    f->coords[ax][k] = L->origin[ax] + (double)k * L->spacing[ax];
            }
        }
    }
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
    r.pos = a->at;
    if ((s = read_doubles(&r, a->name, a->type, cells, &f->alpha)))
        goto done;
    if ((s = vof_check_alpha(f, name, b->err)))
        goto done;
    f->bytes = b->used;
done:
    legacy_free(L);
    free(L);
    if (s) {
        dr_vof_field_destroy(f);
        return s;
    }
    *out = f;
    return DR_OK;
}
