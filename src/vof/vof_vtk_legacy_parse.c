/* vof_vtk_legacy_parse.c — the keyword pass over a VTK legacy file: the
 * header (version line, title, ASCII or BINARY), the dataset's geometry
 * (DIMENSIONS, ORIGIN, SPACING, *_COORDINATES, POINTS, CELLS, CELL_TYPES,
 * read as they come) and the attribute blocks of CELL_DATA / POINT_DATA,
 * whose scalar cell arrays are remembered with their place and skipped. */
#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "vof_vtk_legacy.h"

void lg_file_free(lg_file *L)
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
static dr_status attributes(lg_reader *r, lg_file *L, size_t n, int cells, char *kw,
                            size_t kw_cap)
{
    char w1[128], w2[64], w3[64];
    for (;;) {
        size_t at = vof_text_token(&r->t);
        if (!lg_word(r, kw, kw_cap))
            return DR_OK;
        dr_status s = DR_OK;
        if (strcasecmp(kw, "SCALARS") == 0) {
            lg_word(r, w1, sizeof w1);
            lg_word(r, w2, sizeof w2);
            size_t comps = 1, save = r->t.pos;
            if (!lg_count(r, &comps)) {
                r->t.pos = save;
                comps = 1;
            }
            save = r->t.pos;
            if (lg_word(r, w3, sizeof w3) && strcasecmp(w3, "LOOKUP_TABLE") == 0)
                lg_word(r, w3, sizeof w3);
            else
                r->t.pos = save;
            if (comps < 1 || comps > 16 || n > SIZE_MAX / 16)
                return lg_fail(r, at, "SCALARS %s: %zu components (1 to 16)", w1, comps);
            if (cells && L->array_count < LG_MAX_ARRAYS) {
                lg_cell_array *a = &L->arrays[L->array_count++];
                snprintf(a->name, sizeof a->name, "%s", w1);
                snprintf(a->type, sizeof a->type, "%s", w2);
                a->comps = comps;
                a->at = r->t.pos;
            }
            s = lg_values(r, w1, w2, n * comps, NULL);
        } else if (strcasecmp(kw, "FIELD") == 0) {
            size_t k;
            lg_word(r, w1, sizeof w1);
            if (!lg_count(r, &k))
                return lg_fail(r, r->t.pos, "FIELD %s: expected the number of arrays", w1);
            for (size_t j = 0; j < k && !s; j++) {
                size_t comps, tuples, aat = vof_text_token(&r->t);
                if (!lg_word(r, w1, sizeof w1) || !lg_count(r, &comps) || !lg_count(r, &tuples) ||
                    !lg_word(r, w2, sizeof w2))
                    return lg_fail(r, aat, "FIELD array %zu: expected NAME COMPONENTS TUPLES TYPE",
                                   j);
                if (comps < 1 || comps > 16 || tuples > SIZE_MAX / 16)
                    return lg_fail(r, aat, "FIELD array %s: %zu components (1 to 16)", w1, comps);
                if (tuples != n)
                    return lg_fail(r, aat, "FIELD array %s has %zu tuples, the %s data %zu", w1,
                                   tuples, cells ? "cell" : "point", n);
                if (cells && L->array_count < LG_MAX_ARRAYS) {
                    lg_cell_array *a = &L->arrays[L->array_count++];
                    snprintf(a->name, sizeof a->name, "%s", w1);
                    snprintf(a->type, sizeof a->type, "%s", w2);
                    a->comps = comps;
                    a->at = r->t.pos;
                }
                s = lg_values(r, w1, w2, tuples * comps, NULL);
                /* VTK 5.1 writes METADATA blocks after arrays. */
                size_t save = r->t.pos;
                if (lg_word(r, w3, sizeof w3) && strcasecmp(w3, "METADATA") == 0) {
                    lg_skip_metadata(r);
                } else {
                    r->t.pos = save;
                }
            }
        } else if (strcasecmp(kw, "VECTORS") == 0 || strcasecmp(kw, "NORMALS") == 0) {
            lg_word(r, w1, sizeof w1);
            lg_word(r, w2, sizeof w2);
            s = lg_values(r, w1, w2, 3 * n, NULL);
        } else if (strcasecmp(kw, "TENSORS") == 0 || strcasecmp(kw, "TENSORS6") == 0) {
            lg_word(r, w1, sizeof w1);
            lg_word(r, w2, sizeof w2);
            s = lg_values(r, w1, w2, (kw[7] == '6' ? 6 : 9) * n, NULL);
        } else if (strcasecmp(kw, "TEXTURE_COORDINATES") == 0) {
            size_t dim;
            lg_word(r, w1, sizeof w1);
            if (!lg_count(r, &dim) || dim < 1 || dim > 3)
                return lg_fail(r, r->t.pos, "TEXTURE_COORDINATES %s: dimension 1 to 3", w1);
            lg_word(r, w2, sizeof w2);
            s = lg_values(r, w1, w2, dim * n, NULL);
        } else if (strcasecmp(kw, "COLOR_SCALARS") == 0) {
            size_t m;
            lg_word(r, w1, sizeof w1);
            if (!lg_count(r, &m) || m < 1 || m > 4)
                return lg_fail(r, r->t.pos, "COLOR_SCALARS %s: 1 to 4 values", w1);
            s = lg_values(r, w1, r->binary ? "unsigned_char" : "float", m * n, NULL);
        } else if (strcasecmp(kw, "LOOKUP_TABLE") == 0) {
            size_t m;
            lg_word(r, w1, sizeof w1);
            if (!lg_count(r, &m))
                return lg_fail(r, r->t.pos, "LOOKUP_TABLE %s: expected its size", w1);
            if (m > SIZE_MAX / 4)
                return lg_fail(r, at, "LOOKUP_TABLE %s: size %zu too large", w1, m);
            s = lg_values(r, w1, r->binary ? "unsigned_char" : "float", 4 * m, NULL);
        } else if (strcasecmp(kw, "METADATA") == 0) {
            lg_skip_metadata(r);
        } else {
            r->t.pos = at; /* CELL_DATA / POINT_DATA: back to the caller */
            return DR_OK;
        }
        if (s)
            return s;
    }
}

dr_status lg_parse(lg_reader *r, lg_file *L)
{
    char kw[64], w[64];
    /* Line 1: "# vtk DataFile Version x.y"; line 2: title; line 3: format. */
    if (r->t.size < 22 || strncmp((const char *)r->t.d, "# vtk DataFile Version", 22) != 0)
        return lg_fail(r, 0, "not a VTK legacy file (it must start with \"# vtk DataFile "
                             "Version\")");
    vof_text_next_line(&r->t);
    vof_text_next_line(&r->t);
    size_t at = vof_text_token(&r->t);
    lg_word(r, w, sizeof w);
    if (strcasecmp(w, "BINARY") == 0)
        r->binary = 1;
    else if (strcasecmp(w, "ASCII") != 0)
        return lg_fail(r, at, "line 3 must be ASCII or BINARY, got \"%s\"", w);
    at = vof_text_token(&r->t);
    if (!lg_word(r, kw, sizeof kw) || strcasecmp(kw, "DATASET") != 0)
        return lg_fail(r, at, "expected DATASET");
    lg_word(r, w, sizeof w);
    if (strcasecmp(w, "STRUCTURED_POINTS") == 0)
        L->dataset = LG_STRUCTURED_POINTS;
    else if (strcasecmp(w, "RECTILINEAR_GRID") == 0)
        L->dataset = LG_RECTILINEAR_GRID;
    else if (strcasecmp(w, "UNSTRUCTURED_GRID") == 0)
        L->dataset = LG_UNSTRUCTURED_GRID;
    else
        return vof_text_fail(&r->t, DR_ERR_UNSUPPORTED, at,
                             "DATASET %s is not supported (STRUCTURED_POINTS, "
                             "RECTILINEAR_GRID, UNSTRUCTURED_GRID are)", w);
    L->spacing[0] = L->spacing[1] = L->spacing[2] = 1.0;
    for (;;) {
        at = vof_text_token(&r->t);
        if (!lg_word(r, kw, sizeof kw))
            return DR_OK;
        dr_status s = DR_OK;
        size_t n;
        if (strcasecmp(kw, "DIMENSIONS") == 0) {
            for (int a = 0; a < 3; a++)
                if (!lg_count(r, &L->dims[a]) || L->dims[a] < 1 || L->dims[a] > (1u << 24))
                    return lg_fail(r, at, "DIMENSIONS: expected three point counts in [1, 2^24]");
            L->has_dims = 1;
        } else if (strcasecmp(kw, "ORIGIN") == 0 || strcasecmp(kw, "SPACING") == 0 ||
                   strcasecmp(kw, "ASPECT_RATIO") == 0) {
            double *dst = kw[0] == 'O' || kw[0] == 'o' ? L->origin : L->spacing;
            int was = r->binary;
            r->binary = 0; /* these are text even in binary files */
            s = lg_values(r, kw, "double", 3, dst);
            r->binary = was;
            for (int a = 0; a < 3 && !s; a++)
                if (!isfinite(dst[a]) || (dst == L->spacing && !(dst[a] > 0.0)))
                    return lg_fail(r, at, "%s: values must be finite%s", kw,
                                   dst == L->spacing ? " and > 0" : "");
        } else if (strcasecmp(kw, "X_COORDINATES") == 0 || strcasecmp(kw, "Y_COORDINATES") == 0 ||
                   strcasecmp(kw, "Z_COORDINATES") == 0) {
            int a = toupper((unsigned char)kw[0]) - 'X';
            if (!lg_count(r, &n) || !lg_word(r, w, sizeof w))
                return lg_fail(r, at, "%s: expected COUNT TYPE", kw);
            free(L->coords[a]);
            L->coords[a] = NULL;
            L->coord_n[a] = n;
            s = lg_read_doubles(r, kw, w, n, &L->coords[a]);
        } else if (strcasecmp(kw, "POINTS") == 0) {
            if (!lg_count(r, &n) || !lg_word(r, w, sizeof w) || n > SIZE_MAX / 3)
                return lg_fail(r, at, "POINTS: expected COUNT TYPE");
            free(L->points);
            L->points = NULL;
            L->n_points = n;
            s = lg_read_doubles(r, "POINTS", w, 3 * n, &L->points);
        } else if (strcasecmp(kw, "CELLS") == 0) {
            size_t m;
            if (!lg_count(r, &n) || !lg_count(r, &m))
                return lg_fail(r, at, "CELLS: expected COUNT SIZE");
            size_t save = r->t.pos;
            lg_word(r, w, sizeof w);
            free(L->cells_raw);
            L->cells_raw = NULL;
            if (strcasecmp(w, "OFFSETS") == 0) {
                /* 5.1: CELLS n+1 m, OFFSETS type (n+1 values), CONNECTIVITY type (m values). */
                if (n == 0)
                    return lg_fail(r, at, "CELLS: the 5.1 layout needs at least one offset");
                lg_word(r, w, sizeof w);
                if ((s = lg_read_ints(r, "OFFSETS", w, n, &L->offsets51)))
                    return s;
                size_t cat = vof_text_token(&r->t);
                if (!lg_word(r, kw, sizeof kw) || strcasecmp(kw, "CONNECTIVITY") != 0)
                    return lg_fail(r, cat, "expected CONNECTIVITY after OFFSETS");
                lg_word(r, w, sizeof w);
                L->cells_n = n - 1;
                L->cells_size = m;
                s = lg_read_ints(r, "CONNECTIVITY", w, m, &L->cells_raw);
            } else {
                r->t.pos = save;
                L->cells_n = n;
                L->cells_size = m;
                s = lg_read_ints(r, "CELLS", "int", m, &L->cells_raw);
            }
        } else if (strcasecmp(kw, "CELL_TYPES") == 0) {
            if (!lg_count(r, &n))
                return lg_fail(r, at, "CELL_TYPES: expected COUNT");
            free(L->types);
            L->types = NULL;
            L->types_n = n;
            s = lg_read_ints(r, "CELL_TYPES", "int", n, &L->types);
        } else if (strcasecmp(kw, "FIELD") == 0) {
            /* Dataset field data (TimeValue...): skipped. */
            size_t k;
            lg_word(r, w, sizeof w);
            if (!lg_count(r, &k))
                return lg_fail(r, at, "FIELD: expected the number of arrays");
            for (size_t j = 0; j < k && !s; j++) {
                size_t comps, tuples;
                char name[128];
                size_t aat = vof_text_token(&r->t);
                if (!lg_word(r, name, sizeof name) || !lg_count(r, &comps) ||
                    !lg_count(r, &tuples) || !lg_word(r, w, sizeof w) || comps > 64 ||
                    tuples > SIZE_MAX / 64)
                    return lg_fail(r, aat, "FIELD array %zu: expected NAME COMPONENTS TUPLES TYPE",
                                   j);
                s = lg_values(r, name, w, comps * tuples, NULL);
            }
        } else if (strcasecmp(kw, "CELL_DATA") == 0 || strcasecmp(kw, "POINT_DATA") == 0) {
            int cells = toupper((unsigned char)kw[0]) == 'C';
            if (!lg_count(r, &n))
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
