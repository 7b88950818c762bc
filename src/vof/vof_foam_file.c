/* vof_foam_file.c — the OpenFOAM file format: C/C++ comments, the FoamFile
 * header dictionary, and lists written as `N ( ... )`, `N{value}` (every
 * element equal) or, in binary files, `N (` + N raw elements + `)`. */
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "vof_foam_file.h"

dr_status foam_fail(foam_file *f, size_t at, const char *fmt, ...)
{
    char msg[768];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    dr_status st = DR_ERR_PARSE;
    if (at > f->size)
        at = f->size;
    if (f->binary)
        dr_error_set(f->budget->err, st, "%s: byte offset %zu: %s", f->name, at, msg);
    else
        dr_error_set(f->budget->err, st, "%s:%zu: %s", f->name, vof_line_of(f->data, f->data + at),
                     msg);
    return st;
}

/* Skips blanks and comments. */
static void skip_space(foam_file *f)
{
    const unsigned char *d = f->data;
    while (f->pos < f->size) {
        unsigned char c = d[f->pos];
        if (isspace(c)) {
            f->pos++;
        } else if (c == '/' && f->pos + 1 < f->size && d[f->pos + 1] == '/') {
            while (f->pos < f->size && d[f->pos] != '\n')
                f->pos++;
        } else if (c == '/' && f->pos + 1 < f->size && d[f->pos + 1] == '*') {
            f->pos += 2;
            while (f->pos + 1 < f->size && !(d[f->pos] == '*' && d[f->pos + 1] == '/'))
                f->pos++;
            f->pos = f->pos + 2 <= f->size ? f->pos + 2 : f->size;
        } else {
            break;
        }
    }
}

static int is_punct(unsigned char c)
{
    return c == '(' || c == ')' || c == '{' || c == '}' || c == ';' || c == '[' || c == ']' ||
           c == '"';
}

/* Reads a word (up to blanks or punctuation, or a quoted string without its
 * quotes) into buf. Returns its length, 0 at punctuation or the end. */
static size_t read_word(foam_file *f, char *buf, size_t cap)
{
    skip_space(f);
    size_t n = 0;
    if (f->pos < f->size && f->data[f->pos] == '"') {
        f->pos++;
        while (f->pos < f->size && f->data[f->pos] != '"') {
            if (n + 1 < cap)
                buf[n++] = (char)f->data[f->pos];
            f->pos++;
        }
        if (f->pos < f->size)
            f->pos++;
        buf[n] = '\0';
        return n ? n : 1;
    }
    while (f->pos < f->size && !isspace(f->data[f->pos]) && !is_punct(f->data[f->pos]) &&
           f->data[f->pos] != '\0') {
        if (n + 1 < cap)
            buf[n++] = (char)f->data[f->pos];
        f->pos++;
    }
    buf[n] = '\0';
    return n;
}

static int expect_char(foam_file *f, char c)
{
    skip_space(f);
    if (f->pos < f->size && f->data[f->pos] == (unsigned char)c) {
        f->pos++;
        return 1;
    }
    return 0;
}

static void describe_here(foam_file *f, char *buf, size_t cap)
{
    if (f->pos >= f->size) {
        snprintf(buf, cap, "the end of the file");
        return;
    }
    size_t n = 0;
    while (f->pos + n < f->size && n < 24 && !isspace(f->data[f->pos + n]) &&
           f->data[f->pos + n] != '\0')
        n++;
    if (n == 0)
        n = 1;
    char text[32];
    for (size_t k = 0; k < n; k++)
        text[k] = isprint(f->data[f->pos + k]) ? (char)f->data[f->pos + k] : '?';
    text[n] = '\0';
    snprintf(buf, cap, "\"%s\"", text);
}

static dr_status parse_header(foam_file *f)
{
    size_t save = f->pos;
    char word[128];
    if (read_word(f, word, sizeof word) == 0 || strcmp(word, "FoamFile") != 0) {
        f->pos = save; /* no header: plain ASCII with the default sizes */
        return DR_OK;
    }
    size_t at = f->pos;
    if (!expect_char(f, '{'))
        return foam_fail(f, at, "expected '{' after FoamFile");
    for (;;) {
        if (expect_char(f, '}'))
            return DR_OK;
        at = f->pos;
        char key[64], value[128];
        if (read_word(f, key, sizeof key) == 0)
            return foam_fail(f, at, "the FoamFile header is not closed with '}'");
        value[0] = '\0';
        size_t vn = 0;
        while (!expect_char(f, ';')) {
            char part[128];
            size_t vat = f->pos;
            if (read_word(f, part, sizeof part) == 0)
                return foam_fail(f, vat, "FoamFile entry \"%s\": expected 'value;'", key);
            int w = snprintf(value + vn, sizeof value - vn, "%s%s", vn ? " " : "", part);
            vn = w > 0 && (size_t)w < sizeof value - vn ? vn + (size_t)w : sizeof value - 1;
        }
        if (strcmp(key, "format") == 0) {
            if (strcmp(value, "binary") == 0)
                f->binary = 1;
            else if (strcmp(value, "ascii") != 0)
                return foam_fail(f, at, "format \"%s\": expected ascii or binary", value);
        } else if (strcmp(key, "class") == 0) {
            snprintf(f->class_name, sizeof f->class_name, "%s", value);
        } else if (strcmp(key, "arch") == 0) {
            f->big_endian = strstr(value, "MSB") != NULL;
            const char *l = strstr(value, "label="), *s = strstr(value, "scalar=");
            if (l)
                f->label_bytes = atoi(l + 6) / 8;
            if (s)
                f->scalar_bytes = atoi(s + 7) / 8;
            if ((f->label_bytes != 4 && f->label_bytes != 8) ||
                (f->scalar_bytes != 4 && f->scalar_bytes != 8))
                return foam_fail(f, at, "arch \"%s\": labels must be 32 or 64 bits, scalars 32 "
                                        "or 64 bits", value);
        }
    }
}

dr_status foam_open(foam_file *f, const char *name, const void *bytes, size_t size,
                    vof_budget *b)
{
    memset(f, 0, sizeof *f);
    f->name = name;
    f->budget = b;
    f->label_bytes = 4;
    f->scalar_bytes = 8;
    const unsigned char *in = bytes;
    if (size >= 2 && in[0] == 0x1f && in[1] == 0x8b) {
        const char *outer = b->name;
        b->name = name;
        dr_status s = vof_gunzip(b, in, size, &f->data, &f->size);
        b->name = outer;
        if (s)
            return s;
    } else {
        if (!(f->data = vof_alloc(b, size + 1, 1, "bytes of file")))
            return DR_ERR_NOMEM;
        if (size)
            memcpy(f->data, in, size);
        f->data[size] = '\0';
        f->size = size;
    }
    dr_status s = parse_header(f);
    if (s)
        foam_close(f); /* the caller only closes what opened */
    return s;
}

void foam_close(foam_file *f)
{
    if (f->data) {
        vof_release(f->budget, f->size + 1, 1);
        free(f->data);
    }
    f->data = NULL;
}

/* A decimal count: digits only, no sign. */
static int read_count(foam_file *f, size_t *out)
{
    skip_space(f);
    size_t p = f->pos, v = 0;
    if (p >= f->size || !isdigit(f->data[p]))
        return 0;
    while (p < f->size && isdigit(f->data[p])) {
        size_t d = (size_t)(f->data[p] - '0');
        if (v > (SIZE_MAX - d) / 10)
            return 0;
        v = v * 10 + d;
        p++;
    }
    f->pos = p;
    *out = v;
    return 1;
}

static int read_real(foam_file *f, double *out)
{
    skip_space(f);
    if (f->pos >= f->size)
        return 0;
    const char *s = (const char *)f->data + f->pos;
    char *end;
    errno = 0;
    double v = strtod(s, &end);
    if (end == s || (size_t)(end - (const char *)f->data) > f->size)
        return 0;
    f->pos = (size_t)(end - (const char *)f->data);
    *out = v;
    return 1;
}

static uint64_t load_uint(const unsigned char *p, int bytes, int big)
{
    uint64_t v = 0;
    for (int k = 0; k < bytes; k++)
        v |= (uint64_t)p[big ? bytes - 1 - k : k] << (8 * k);
    return v;
}

static double load_scalar(const unsigned char *p, int bytes, int big)
{
    uint64_t u = load_uint(p, bytes, big);
    if (bytes == 4) {
        uint32_t u32 = (uint32_t)u;
        float x;
        memcpy(&x, &u32, sizeof x);
        return (double)x;
    }
    double x;
    memcpy(&x, &u, sizeof x);
    return x;
}

/* Reads "N" then "(" or "{" and checks N against what the rest of the file
 * can hold: ASCII elements take at least min_ascii bytes, binary ones
 * exactly elem_bytes. *braced: the `N{value}` form. */
static dr_status list_start(foam_file *f, const char *what, size_t min_ascii, size_t elem_bytes,
                            size_t *count, int *braced)
{
    size_t at = f->pos;
    char here[48];
    if (!read_count(f, count)) {
        skip_space(f);
        describe_here(f, here, sizeof here);
        return foam_fail(f, f->pos, "expected the number of %s, got %s", what, here);
    }
    skip_space(f);
    *braced = 0;
    if (f->pos < f->size && f->data[f->pos] == '{') {
        f->pos++;
        *braced = 1;
        return DR_OK;
    }
    if (!expect_char(f, '(')) {
        describe_here(f, here, sizeof here);
        return foam_fail(f, f->pos, "expected '(' after the count of %s, got %s", what, here);
    }
    size_t left = f->size - f->pos;
    if (f->binary && elem_bytes) {
        if (*count > left / elem_bytes)
            return foam_fail(f, at,
                             "%zu %s declared: %.0f bytes, but only %zu bytes are left in the "
                             "file", *count, what, (double)*count * (double)elem_bytes, left);
    } else if (*count > left / min_ascii + 1) {
        return foam_fail(f, at,
                         "%zu %s declared, but the %zu bytes left in the file can hold at most "
                         "%zu", *count, what, left, left / min_ascii + 1);
    }
    return DR_OK;
}

static dr_status list_end(foam_file *f, const char *what, int braced)
{
    char here[48];
    if (!expect_char(f, braced ? '}' : ')')) {
        describe_here(f, here, sizeof here);
        return foam_fail(f, f->pos, "expected '%c' closing the %s, got %s", braced ? '}' : ')',
                         what, here);
    }
    return DR_OK;
}

dr_status foam_read_labels(foam_file *f, const char *what, uint32_t **out, size_t *count)
{
    *out = NULL;
    int braced;
    dr_status s = list_start(f, what, 2, (size_t)f->label_bytes, count, &braced);
    if (s)
        return s;
    uint32_t *v = vof_alloc(f->budget, *count, sizeof *v, what);
    if (!v)
        return DR_ERR_NOMEM;
    if (f->binary && !braced) {
        const unsigned char *p = f->data + f->pos;
        for (size_t i = 0; i < *count; i++, p += f->label_bytes) {
            uint64_t u = load_uint(p, f->label_bytes, f->big_endian);
            int64_t sv = f->label_bytes == 4 ? (int64_t)(int32_t)(uint32_t)u : (int64_t)u;
            if (sv < 0 || sv > (int64_t)UINT32_MAX - 1) {
                free(v);
                return foam_fail(f, (size_t)(p - f->data), "%s %zu: label %lld out of range",
                                 what, i, (long long)sv);
            }
            v[i] = (uint32_t)sv;
        }
        f->pos += *count * (size_t)f->label_bytes;
    } else {
        size_t n = braced ? 1 : *count; /* N{value}: one value for all */
        for (size_t i = 0; i < n; i++) {
            size_t at = f->pos;
            double x;
            if (!read_real(f, &x) || x != floor(x) || x < 0 || x > 4294967294.0) {
                free(v);
                char here[48];
                f->pos = at;
                skip_space(f);
                describe_here(f, here, sizeof here);
                return foam_fail(f, f->pos, "%s %zu: expected a label (an integer >= 0), got %s",
                                 what, i, here);
            }
            if (i < *count)
                v[i] = (uint32_t)x;
        }
        for (size_t i = 1; braced && i < *count; i++)
            v[i] = v[0];
    }
    if ((s = list_end(f, what, braced))) {
        free(v);
        return s;
    }
    *out = v;
    return DR_OK;
}

dr_status foam_read_points(foam_file *f, double **out, size_t *count)
{
    *out = NULL;
    int braced;
    dr_status s = list_start(f, "points", 7, 3 * (size_t)f->scalar_bytes, count, &braced);
    if (s)
        return s;
    if (braced)
        return foam_fail(f, f->pos, "points written as N{...}: expected a list of (x y z)");
    double *v = vof_alloc(f->budget, *count, 3 * sizeof *v, "points");
    if (!v)
        return DR_ERR_NOMEM;
    if (f->binary) {
        const unsigned char *p = f->data + f->pos;
        for (size_t i = 0; i < 3 * *count; i++, p += f->scalar_bytes)
            v[i] = load_scalar(p, f->scalar_bytes, f->big_endian);
        f->pos += *count * 3 * (size_t)f->scalar_bytes;
    } else {
        for (size_t i = 0; i < *count; i++) {
            size_t at = f->pos;
            if (!expect_char(f, '(') || !read_real(f, &v[3 * i]) || !read_real(f, &v[3 * i + 1]) ||
                !read_real(f, &v[3 * i + 2]) || !expect_char(f, ')')) {
                free(v);
                f->pos = at;
                skip_space(f);
                return foam_fail(f, f->pos, "point %zu: expected (x y z)", i);
            }
        }
    }
    for (size_t i = 0; i < 3 * *count; i++)
        if (!isfinite(v[i])) {
            free(v);
            return foam_fail(f, f->pos, "point %zu is not finite", i / 3);
        }
    if ((s = list_end(f, "points", 0))) {
        free(v);
        return s;
    }
    *out = v;
    return DR_OK;
}

dr_status foam_read_faces(foam_file *f, size_t **offsets, uint32_t **labels, size_t *count)
{
    *offsets = NULL;
    *labels = NULL;
    dr_status s;
    if (strcmp(f->class_name, "faceCompactList") == 0) {
        uint32_t *off32 = NULL, *lab = NULL;
        size_t n_off, n_lab;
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
                         : foam_fail(f, f->pos, "faceCompactList: the offsets list is empty");
        }
        for (size_t i = 0; i < n_off; i++) {
            off[i] = off32[i];
            if ((i == 0 && off[0] != 0) || (i && off[i] < off[i - 1]) || off[i] > n_lab) {
                free(off32);
                free(lab);
                free(off);
                return foam_fail(f, f->pos,
                                 "faceCompactList: offset %zu (%zu) is not in order within "
                                 "[0, %zu]", i, (size_t)off32[i], n_lab);
            }
        }
        free(off32);
        size_t last = off[n_off - 1];
        if (last != n_lab) {
            free(lab);
            free(off);
            return foam_fail(f, f->pos, "faceCompactList: the last offset is %zu, the labels "
                                        "number %zu", last, n_lab);
        }
        *offsets = off;
        *labels = lab;
        *count = n_off - 1;
        return DR_OK;
    }
    if (f->binary)
        return foam_fail(f, f->pos, "binary faces must be a faceCompactList (class \"%s\")",
                         f->class_name);
    int braced;
    if ((s = list_start(f, "faces", 8, 0, count, &braced)))
        return s;
    if (braced)
        return foam_fail(f, f->pos, "faces written as N{...}: expected a list of n(a b c ...)");
    /* Pass 1 counts the labels, pass 2 stores them: both sizes are known
     * before anything is allocated. */
    size_t start = f->pos, total = 0;
    for (size_t i = 0; i < *count; i++) {
        size_t k;
        size_t at = f->pos;
        if (!read_count(f, &k) || !expect_char(f, '(')) {
            f->pos = at;
            skip_space(f);
            return foam_fail(f, f->pos, "face %zu: expected n(a b c ...)", i);
        }
        if (k < 3 || k > (f->size - f->pos) / 2 + 1)
            return foam_fail(f, at, "face %zu: %zu points (a face has at least 3, and the file "
                                    "cannot hold more than %zu)", i, k, (f->size - f->pos) / 2 + 1);
        for (size_t j = 0; j < k; j++) {
            double x;
            if (!read_real(f, &x))
                return foam_fail(f, f->pos, "face %zu: expected %zu point labels", i, k);
        }
        if (!expect_char(f, ')'))
            return foam_fail(f, f->pos, "face %zu: expected ')' after %zu labels", i, k);
        total += k;
    }
    size_t *off = vof_alloc(f->budget, *count + 1, sizeof *off, "face offsets");
    uint32_t *lab = off ? vof_alloc(f->budget, total, sizeof *lab, "face point labels") : NULL;
    if (!off || !lab) {
        free(off);
        return DR_ERR_NOMEM;
    }
    f->pos = start;
    off[0] = 0;
    for (size_t i = 0, m = 0; i < *count; i++) {
        size_t k;
        read_count(f, &k);
        expect_char(f, '(');
        for (size_t j = 0; j < k; j++) {
            size_t at = f->pos;
            double x;
            read_real(f, &x);
            if (x != floor(x) || x < 0 || x > 4294967294.0) {
                free(off);
                free(lab);
                return foam_fail(f, at, "face %zu: point label %g is not an integer >= 0", i, x);
            }
            lab[m++] = (uint32_t)x;
        }
        expect_char(f, ')');
        off[i + 1] = m;
    }
    if ((s = list_end(f, "faces", 0))) {
        free(off);
        free(lab);
        return s;
    }
    *offsets = off;
    *labels = lab;
    return DR_OK;
}

dr_status foam_read_internal_field(foam_file *f, int *uniform, double *uniform_value,
                                   double **values, size_t *count)
{
    *values = NULL;
    *uniform = 0;
    *count = 0;
    /* Find the keyword internalField at the top level (not inside a
     * sub-dictionary such as boundaryField). */
    int depth = 0;
    char word[128];
    for (;;) {
        skip_space(f);
        if (f->pos >= f->size)
            return foam_fail(f, f->size, "no internalField entry");
        unsigned char c = f->data[f->pos];
        if (c == '{' || c == '(' || c == '[') {
            depth++;
            f->pos++;
            continue;
        }
        if (c == '}' || c == ')' || c == ']') {
            depth--;
            f->pos++;
            continue;
        }
        if (c == ';' || c == '"') {
            if (c == '"')
                read_word(f, word, sizeof word);
            else
                f->pos++;
            continue;
        }
        size_t n = read_word(f, word, sizeof word);
        if (n == 0) {
            f->pos++;
            continue;
        }
        if (depth == 0 && strcmp(word, "internalField") == 0)
            break;
    }
    size_t at = f->pos;
    read_word(f, word, sizeof word);
    if (strcmp(word, "uniform") == 0) {
        at = f->pos;
        if (!read_real(f, uniform_value) || !expect_char(f, ';'))
            return foam_fail(f, at, "internalField uniform: expected a scalar and ';' (a vector "
                                    "field is not a volume fraction)");
        if (!isfinite(*uniform_value))
            return foam_fail(f, at, "internalField uniform: the value is not finite");
        *uniform = 1;
        return DR_OK;
    }
    if (strcmp(word, "nonuniform") != 0)
        return foam_fail(f, at, "internalField: expected uniform or nonuniform, got \"%s\"", word);
    at = f->pos;
    read_word(f, word, sizeof word);
    if (strcmp(word, "List<scalar>") != 0)
        return foam_fail(f, at, "internalField nonuniform: expected List<scalar>, got \"%s\" "
                                "(the field must be a scalar volume fraction)", word);
    int braced;
    dr_status s = list_start(f, "field values", 2, (size_t)f->scalar_bytes, count, &braced);
    if (s)
        return s;
    double *v = vof_alloc(f->budget, *count, sizeof *v, "field values");
    if (!v)
        return DR_ERR_NOMEM;
    if (f->binary && !braced) {
        const unsigned char *p = f->data + f->pos;
        for (size_t i = 0; i < *count; i++, p += f->scalar_bytes)
            v[i] = load_scalar(p, f->scalar_bytes, f->big_endian);
        f->pos += *count * (size_t)f->scalar_bytes;
    } else {
        size_t n = braced ? 1 : *count;
        for (size_t i = 0; i < n; i++) {
            size_t vat = f->pos;
            double x;
            if (!read_real(f, &x)) {
                free(v);
                char here[48];
                f->pos = vat;
                skip_space(f);
                describe_here(f, here, sizeof here);
                return foam_fail(f, f->pos, "field value %zu: expected a number, got %s", i, here);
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
            return foam_fail(f, f->pos, "field value %zu is not finite", i);
        }
    if ((s = list_end(f, "field values", braced))) {
        free(v);
        return s;
    }
    *values = v;
    return DR_OK;
}
