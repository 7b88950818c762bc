/* vof_foam_lists.c — the lists of an OpenFOAM case's files: labelList
 * (owner, neighbour), vectorField (points), faceList / faceCompactList
 * (faces) and a volScalarField's internalField, ASCII or binary. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "vof_foam_file.h"

/* An ASCII label: an integer in [0, 2^32 - 2] (the largest is kept free, so
 * a label + 1 still fits). */
static int label_value(double x)
{
    return x == floor(x) && x >= 0 && x <= 4294967294.0;
}

static double load_scalar(const foam_file *f, const unsigned char *p)
{
    return vof_load_number(p, f->scalar_bytes, 1, 1, f->big_endian);
}

dr_status foam_read_labels(foam_file *f, const char *what, uint32_t **out, size_t *count)
{
    vof_text *t = &f->text;
    *out = NULL;
    int braced;
    dr_status s = foam_list_start(f, what, 2, (size_t)f->label_bytes, count, &braced);
    if (s)
        return s;
    uint32_t *v = vof_alloc(f->budget, *count, sizeof *v, what);
    if (!v)
        return DR_ERR_NOMEM;
    if (f->binary && !braced) {
        const unsigned char *p = t->d + t->pos;
        for (size_t i = 0; i < *count; i++, p += f->label_bytes) {
            uint64_t u = vof_load_uint(p, f->label_bytes, f->big_endian);
            int64_t sv = f->label_bytes == 4 ? (int64_t)(int32_t)(uint32_t)u : (int64_t)u;
            if (sv < 0 || sv > (int64_t)UINT32_MAX - 1) {
                free(v);
                return foam_fail(f, (size_t)(p - t->d), "%s %zu: label %lld out of range", what,
                                 i, (long long)sv);
            }
            v[i] = (uint32_t)sv;
        }
        t->pos += *count * (size_t)f->label_bytes;
    } else {
        size_t n = braced ? 1 : *count; /* N{value}: one value for all */
        for (size_t i = 0; i < n; i++) {
            double x;
            size_t at = vof_text_token(t);
            if (!vof_text_real(t, &x) || !label_value(x)) {
                free(v);
                char here[48];
                t->pos = at;
                vof_text_describe(t, here, sizeof here);
                return foam_fail(f, t->pos, "%s %zu: expected a label (an integer >= 0), got %s",
                                 what, i, here);
            }
            if (i < *count)
                v[i] = (uint32_t)x;
        }
        for (size_t i = 1; braced && i < *count; i++)
            v[i] = v[0];
    }
    if ((s = foam_list_end(f, what, braced))) {
        free(v);
        return s;
    }
    *out = v;
    return DR_OK;
}

dr_status foam_read_points(foam_file *f, double **out, size_t *count)
{
    vof_text *t = &f->text;
    *out = NULL;
    int braced;
    dr_status s = foam_list_start(f, "points", 7, 3 * (size_t)f->scalar_bytes, count, &braced);
    if (s)
        return s;
    if (braced)
        return foam_fail(f, t->pos, "points written as N{...}: expected a list of (x y z)");
    double *v = vof_alloc(f->budget, *count, 3 * sizeof *v, "points");
    if (!v)
        return DR_ERR_NOMEM;
    if (f->binary) {
        const unsigned char *p = t->d + t->pos;
        for (size_t i = 0; i < 3 * *count; i++, p += f->scalar_bytes)
            v[i] = load_scalar(f, p);
        t->pos += *count * 3 * (size_t)f->scalar_bytes;
    } else {
        for (size_t i = 0; i < *count; i++) {
            size_t at = t->pos;
            if (!vof_text_char(t, '(') || !vof_text_real(t, &v[3 * i]) ||
                !vof_text_real(t, &v[3 * i + 1]) || !vof_text_real(t, &v[3 * i + 2]) ||
                !vof_text_char(t, ')')) {
                free(v);
                t->pos = at;
                vof_text_skip_blank(t);
                return foam_fail(f, t->pos, "point %zu: expected (x y z)", i);
            }
        }
    }
    for (size_t i = 0; i < 3 * *count; i++)
        if (!isfinite(v[i])) {
            free(v);
            return foam_fail(f, t->pos, "point %zu is not finite", i / 3);
        }
    if ((s = foam_list_end(f, "points", 0))) {
        free(v);
        return s;
    }
    *out = v;
    return DR_OK;
}

/* faceCompactList: the offsets list, then the labels list. */
static dr_status read_compact_faces(foam_file *f, size_t **offsets, uint32_t **labels,
                                    size_t *count)
{
    uint32_t *off32 = NULL, *lab = NULL;
    size_t n_off, n_lab;
    dr_status s;
    if ((s = foam_read_labels(f, "face offsets", &off32, &n_off)))
        return s;
    if ((s = foam_read_labels(f, "face point labels", &lab, &n_lab))) {
        free(off32);
        return s;
    }
    size_t *off = n_off ? vof_alloc(f->budget, n_off, sizeof *off, "face offsets") : NULL;
    if (n_off == 0 || !off) {
        free(off32);
        free(lab);
        return n_off ? DR_ERR_NOMEM
                     : foam_fail(f, f->text.pos, "faceCompactList: the offsets list is empty");
    }
    for (size_t i = 0; i < n_off; i++) {
        off[i] = off32[i];
        if ((i == 0 && off[0] != 0) || (i && off[i] < off[i - 1]) || off[i] > n_lab) {
            free(off32);
            free(lab);
            free(off);
            return foam_fail(f, f->text.pos,
                             "faceCompactList: offset %zu (%zu) is not in order within [0, %zu]",
                             i, (size_t)off32[i], n_lab);
        }
    }
    free(off32);
    size_t last = off[n_off - 1];
    if (last != n_lab) {
        free(lab);
        free(off);
        return foam_fail(f, f->text.pos,
                         "faceCompactList: the last offset is %zu, the labels number %zu", last,
                         n_lab);
    }
    *offsets = off;
    *labels = lab;
    *count = n_off - 1;
    return DR_OK;
}

dr_status foam_read_faces(foam_file *f, size_t **offsets, uint32_t **labels, size_t *count)
{
    vof_text *t = &f->text;
    *offsets = NULL;
    *labels = NULL;
    dr_status s;
    if (strcmp(f->class_name, "faceCompactList") == 0)
        return read_compact_faces(f, offsets, labels, count);
    if (f->binary)
        return foam_fail(f, t->pos, "binary faces must be a faceCompactList (class \"%s\")",
                         f->class_name);
    int braced;
    if ((s = foam_list_start(f, "faces", 8, 0, count, &braced)))
        return s;
    if (braced)
        return foam_fail(f, t->pos, "faces written as N{...}: expected a list of n(a b c ...)");
    /* Pass 1 counts the labels, pass 2 stores them: both sizes are known
     * before anything is allocated. */
    size_t start = t->pos, total = 0;
    for (size_t i = 0; i < *count; i++) {
        size_t k;
        size_t at = vof_text_token(t);
        if (!vof_text_count(t, &k) || !vof_text_char(t, '(')) {
            t->pos = at;
            return foam_fail(f, at, "face %zu: expected n(a b c ...)", i);
        }
        if (k < 3 || k > (t->size - t->pos) / 2 + 1)
            return foam_fail(f, at, "face %zu: %zu points (a face has at least 3, and the file "
                                    "cannot hold more than %zu)", i, k, (t->size - t->pos) / 2 + 1);
        for (size_t j = 0; j < k; j++) {
            double x;
            if (!vof_text_real(t, &x))
                return foam_fail(f, t->pos, "face %zu: expected %zu point labels", i, k);
        }
        if (!vof_text_char(t, ')'))
            return foam_fail(f, t->pos, "face %zu: expected ')' after %zu labels", i, k);
        total += k;
    }
    size_t *off = vof_alloc(f->budget, *count + 1, sizeof *off, "face offsets");
    uint32_t *lab = off ? vof_alloc(f->budget, total, sizeof *lab, "face point labels") : NULL;
    if (!off || !lab) {
        free(off);
        return DR_ERR_NOMEM;
    }
    t->pos = start;
    off[0] = 0;
    for (size_t i = 0, m = 0; i < *count; i++) {
        size_t k;
        vof_text_count(t, &k);
        vof_text_char(t, '(');
        for (size_t j = 0; j < k; j++) {
            double x;
            size_t at = vof_text_token(t);
            vof_text_real(t, &x);
            if (!label_value(x)) {
                free(off);
                free(lab);
                return foam_fail(f, at, "face %zu: point label %g is not an integer >= 0", i, x);
            }
            lab[m++] = (uint32_t)x;
        }
        vof_text_char(t, ')');
        off[i + 1] = m;
    }
    if ((s = foam_list_end(f, "faces", 0))) {
        free(off);
        free(lab);
        return s;
    }
    *offsets = off;
    *labels = lab;
    return DR_OK;
}

/* Moves the cursor past the keyword internalField at the top level (not
 * inside a sub-dictionary such as boundaryField). */
static dr_status find_internal_field(foam_file *f)
{
    vof_text *t = &f->text;
    int depth = 0;
    char word[128];
    for (;;) {
        vof_text_skip_blank(t);
        if (t->pos >= t->size)
            return foam_fail(f, t->size, "no internalField entry");
        unsigned char c = t->d[t->pos];
        if (c == '{' || c == '(' || c == '[') {
            depth++;
            t->pos++;
        } else if (c == '}' || c == ')' || c == ']') {
            depth--;
            t->pos++;
        } else if (c == ';') {
            t->pos++;
        } else if (c == '"') {
            foam_word(f, word, sizeof word);
        } else if (foam_word(f, word, sizeof word) == 0) {
            t->pos++;
        } else if (depth == 0 && strcmp(word, "internalField") == 0) {
            return DR_OK;
        }
    }
}

dr_status foam_read_internal_field(foam_file *f, int *uniform, double *uniform_value,
                                   double **values, size_t *count)
{
    vof_text *t = &f->text;
    *values = NULL;
    *uniform = 0;
    *count = 0;
    dr_status s = find_internal_field(f);
    if (s)
        return s;
    char word[128];
    size_t at = vof_text_token(t);
    foam_word(f, word, sizeof word);
    if (strcmp(word, "uniform") == 0) {
        at = vof_text_token(t);
        if (!vof_text_real(t, uniform_value) || !vof_text_char(t, ';'))
            return foam_fail(f, at, "internalField uniform: expected a scalar and ';' (a vector "
                                    "field is not a volume fraction)");
        if (!isfinite(*uniform_value))
            return foam_fail(f, at, "internalField uniform: the value is not finite");
        *uniform = 1;
        return DR_OK;
    }
    if (strcmp(word, "nonuniform") != 0)
        return foam_fail(f, at, "internalField: expected uniform or nonuniform, got \"%s\"", word);
    at = vof_text_token(t);
    foam_word(f, word, sizeof word);
    if (strcmp(word, "List<scalar>") != 0)
        return foam_fail(f, at, "internalField nonuniform: expected List<scalar>, got \"%s\" "
                                "(the field must be a scalar volume fraction)", word);
    int braced;
    if ((s = foam_list_start(f, "field values", 2, (size_t)f->scalar_bytes, count, &braced)))
        return s;
    double *v = vof_alloc(f->budget, *count, sizeof *v, "field values");
    if (!v)
        return DR_ERR_NOMEM;
    if (f->binary && !braced) {
        const unsigned char *p = t->d + t->pos;
        for (size_t i = 0; i < *count; i++, p += f->scalar_bytes)
            v[i] = load_scalar(f, p);
        t->pos += *count * (size_t)f->scalar_bytes;
    } else {
        size_t n = braced ? 1 : *count;
        for (size_t i = 0; i < n; i++) {
            double x;
            if (!vof_text_real(t, &x)) {
                free(v);
                char here[48];
                vof_text_describe(t, here, sizeof here);
                return foam_fail(f, t->pos, "field value %zu: expected a number, got %s", i, here);
            }
            if (i < *count)
                v[i] = x;
        }
        for (size_t i = 1; braced && i < *count; i++)
            v[i] = v[0];
    }
    for (size_t i = 0; i < *count; i++)
        if (!isfinite(v[i])) {
            free(v);
            return foam_fail(f, t->pos, "field value %zu is not finite", i);
        }
    if ((s = foam_list_end(f, "field values", braced))) {
        free(v);
        return s;
    }
    *values = v;
    return DR_OK;
}
