/* vof_vtk_legacy_values.c — the words and data blocks of a VTK legacy
 * file: keywords and counts, and the values of a block in ASCII or as
 * big-endian binary of any VTK data type. */
#include <ctype.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "vof_vtk_legacy.h"

dr_status lg_fail(lg_reader *r, size_t at, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    dr_status s = vof_text_failv(&r->t, DR_ERR_PARSE, at, fmt, ap);
    va_end(ap);
    return s;
}

size_t lg_word(lg_reader *r, char *buf, size_t cap)
{
    return vof_text_word(&r->t, NULL, buf, cap);
}

int lg_count(lg_reader *r, size_t *out)
{
    vof_text *t = &r->t;
    vof_text_skip_blank(t);
    size_t at = t->pos;
    if (!vof_text_count(t, out) ||
        (t->pos < t->size && !isspace(t->d[t->pos]) && t->d[t->pos] != '\0')) {
        t->pos = at; /* "12abc" is not a count */
        return 0;
    }
    return 1;
}

void lg_skip_metadata(lg_reader *r)
{
    vof_text *t = &r->t;
    while (t->pos < t->size) {
        vof_text_next_line(t);
        if (t->pos < t->size && (t->d[t->pos] == '\n' || t->d[t->pos] == '\r'))
            break;
    }
}

/* The size of one value of a VTK data type; 0 for an unknown type. */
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
    int is_float = strcasecmp(type, "float") == 0 || strcasecmp(type, "double") == 0;
    int is_unsigned = strncasecmp(type, "unsigned", 8) == 0 ||
                      strcasecmp(type, "vtktypeuint64") == 0 ||
                      strcasecmp(type, "vtktypeuint32") == 0;
    return vof_load_number(p, size, is_float, !is_unsigned, 1);
}

dr_status lg_values(lg_reader *r, const char *what, const char *type, size_t count,
                    double *out)
{
    vof_text *t = &r->t;
    int size = type_size(type);
    if (!size)
        return lg_fail(r, t->pos, "%s: data type \"%s\" is not supported", what, type);
    if (r->binary) {
        vof_text_next_line(t);
        vof_text_binary_from(t, t->pos);
        size_t left = t->size - t->pos;
        if (count > left / (size_t)size)
            return lg_fail(r, t->pos, "%s: %zu values of %d bytes declared, only %zu bytes left",
                           what, count, size, left);
        if (out)
            for (size_t i = 0; i < count; i++)
                out[i] = load_be(t->d + t->pos + i * (size_t)size, type, size);
        t->pos += count * (size_t)size;
        return DR_OK;
    }
    size_t left = t->size - t->pos;
    if (count > left / 2 + 1)
        return lg_fail(r, t->pos, "%s: %zu values declared, but the %zu bytes left can hold at "
                                  "most %zu", what, count, left, left / 2 + 1);
    for (size_t i = 0; i < count; i++) {
        double v;
        if (!vof_text_real(t, &v))
            return lg_fail(r, t->pos, "%s: value %zu of %zu: expected a number", what, i, count);
        if (out)
            out[i] = v;
    }
    return DR_OK;
}

dr_status lg_read_doubles(lg_reader *r, const char *what, const char *type, size_t count,
                          double **out)
{
    *out = NULL;
    size_t left = r->t.size - r->t.pos;
    if (count > left) /* every value takes at least one byte: checked before allocating */
        return lg_fail(r, r->t.pos, "%s: %zu values declared, only %zu bytes left", what, count,
                       left);
    double *v = vof_alloc(r->b, count, sizeof *v, what);
    if (!v)
        return DR_ERR_NOMEM;
    dr_status s = lg_values(r, what, type, count, v);
    if (s) {
        free(v);
        return s;
    }
    *out = v;
    return DR_OK;
}

dr_status lg_read_ints(lg_reader *r, const char *what, const char *type, size_t count,
                       int64_t **out)
{
    double *v;
    dr_status s = lg_read_doubles(r, what, type, count, &v);
    if (s)
        return s;
    int64_t *iv = (int64_t *)(void *)v; /* same size: convert in place */
    for (size_t i = 0; i < count; i++) {
        double x = v[i];
        if (x != floor(x) || fabs(x) > 9.0e15) {
            free(v);
            return lg_fail(r, r->t.pos, "%s: value %zu (%g) is not an integer", what, i, x);
        }
        iv[i] = (int64_t)x;
    }
    *out = iv;
    return DR_OK;
}
