/* vof_xml_array.c — the DataArray codec of VTK XML files: ascii text,
 * base64 inline ("binary"), appended raw or base64 data; each binary form
 * a header (UInt32 or UInt64 words: the byte count, or the zlib block
 * table of vtkZLibDataCompressor) and the values in the file's byte order.
 * Every size a header declares is checked against the data that is there
 * and against the budget before anything is allocated. */
#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "vof_vtk_xml.h"

/* Where an array's binary bytes come from: base64 text or raw bytes. */
typedef struct source {
    int b64;
    const unsigned char *p;
    size_t left; /* raw */
    vof_b64 s;
} source;

static int source_read(source *s, unsigned char *out, size_t n)
{
    if (s->b64)
        return vof_b64_read(&s->s, out, n);
    if (n > s->left)
        return 0;
    memcpy(out, s->p, n);
    s->p += n;
    s->left -= n;
    return 1;
}

/* At most this many bytes can still be read. */
static size_t source_left(const source *s)
{
    return s->b64 ? (size_t)(s->s.end - s->s.p) / 4 * 3 + 3 : s->left;
}

static int read_header_word(const xml_file *x, source *s, uint64_t *out)
{
    unsigned char b[8];
    int n = x->header64 ? 8 : 4;
    if (!source_read(s, b, (size_t)n))
        return 0;
    *out = vof_load_uint(b, n, x->big_endian);
    return 1;
}

typedef struct elem_type {
    const char *name;
    int size, is_float, is_signed;
} elem_type;

static const elem_type *find_type(const char *name)
{
    static const elem_type types[] = {
        {"Int8", 1, 0, 1},    {"UInt8", 1, 0, 0},   {"Int16", 2, 0, 1}, {"UInt16", 2, 0, 0},
        {"Int32", 4, 0, 1},   {"UInt32", 4, 0, 0},  {"Int64", 8, 0, 1}, {"UInt64", 8, 0, 0},
        {"Float32", 4, 1, 1}, {"Float64", 8, 1, 1}, {"Char", 1, 0, 1},  {"UChar", 1, 0, 0}};
    for (size_t i = 0; i < sizeof types / sizeof types[0]; i++)
        if (strcmp(types[i].name, name) == 0)
            return &types[i];
    return NULL;
}

/* format="ascii": the values separated by blanks, counted before they are
 * parsed so the count is known before allocating. */
static dr_status decode_ascii(xml_file *x, const xml_array *a, const char *what, size_t expect,
                              double **out, size_t *count)
{
    size_t n = 0;
    const unsigned char *p = x->t.d + a->body, *e = x->t.d + a->body_end;
    while (p < e) {
        while (p < e && isspace(*p))
            p++;
        if (p >= e)
            break;
        n++;
        while (p < e && !isspace(*p))
            p++;
    }
    if (expect && n != expect)
        return xml_fail(x, a->body, "%s: %zu values, expected %zu", what, n, expect);
    double *v = vof_alloc(x->b, n, sizeof *v, what);
    if (!v)
        return DR_ERR_NOMEM;
    vof_text c = x->t; /* a cursor of its own over the body */
    c.pos = a->body;
    for (size_t i = 0; i < n; i++) {
        size_t at = vof_text_token(&c);
        /* A number is the whole word: "1.5x" is not one. */
        if (!vof_text_real(&c, &v[i]) ||
            (c.d[c.pos] && !isspace(c.d[c.pos]) && c.d[c.pos] != '<')) {
            free(v);
            return xml_fail(x, at, "%s: value %zu is not a number", what, i);
        }
    }
    *out = v;
    *count = n;
    return DR_OK;
}

/* format="binary" (base64 in the body) or "appended": where the bytes
 * start (*origin, for messages). */
static dr_status open_source(xml_file *x, const xml_array *a, const char *what,
                             const char *format, source *s, size_t *origin)
{
    memset(s, 0, sizeof *s);
    if (strcmp(format, "binary") == 0) {
        s->b64 = 1;
        s->s.p = (const char *)x->t.d + a->body;
        s->s.end = (const char *)x->t.d + a->body_end;
        *origin = a->body;
        return DR_OK;
    }
    if (strcmp(format, "appended") != 0)
        return xml_fail(x, a->tag, "%s: format \"%s\" (ascii, binary or appended)", what, format);
    char offs[32] = "";
    if (!x->has_appended)
        return xml_fail(x, a->tag, "%s: format appended but the file has no AppendedData", what);
    if (!xml_attr(x, a->tag, a->tag_end, "offset", offs, sizeof offs))
        return xml_fail(x, a->tag, "%s: appended DataArray without an offset", what);
    char *end;
    unsigned long long off = strtoull(offs, &end, 10);
    if (*end || offs[0] == '-' || off > x->appended_end - x->appended)
        return xml_fail(x, a->tag, "%s: offset %s is past the appended data (%zu bytes)", what,
                        offs, x->appended_end - x->appended);
    *origin = x->appended + (size_t)off;
    if (x->appended_b64) {
        s->b64 = 1;
        s->s.p = (const char *)x->t.d + *origin;
        s->s.end = (const char *)x->t.d + x->appended_end;
    } else {
        s->p = x->t.d + *origin;
        s->left = x->appended_end - *origin;
    }
    return DR_OK;
}

/* Uncompressed: the header word h is the byte count. */
static dr_status read_plain(xml_file *x, source *s, size_t origin, const char *what, uint64_t h,
                            unsigned char **bytes, size_t *nbytes)
{
    if (h > source_left(s))
        return xml_fail(x, origin, "%s: header declares %llu bytes, only %zu are there", what,
                        (unsigned long long)h, source_left(s));
    *nbytes = (size_t)h;
    if (!(*bytes = vof_alloc(x->b, *nbytes, 1, "bytes of array data")))
        return DR_ERR_NOMEM;
    if (!source_read(s, *bytes, *nbytes)) {
        free(*bytes);
        *bytes = NULL;
        return xml_fail(x, origin, "%s: the data is shorter than its header says (%zu bytes) or "
                                   "not valid base64", what, *nbytes);
    }
    return DR_OK;
}

/* vtkZLibDataCompressor: the header is [nblocks, block size, last block's
 * size (0: a full block), compressed size of each block], then the blocks. */
static dr_status read_zlib(xml_file *x, source *s, size_t origin, const char *what,
                           uint64_t nblocks, unsigned char **bytes, size_t *nbytes)
{
    uint64_t bsize, last;
    if (!read_header_word(x, s, &bsize) || !read_header_word(x, s, &last))
        return xml_fail(x, origin, "%s: the compressed header is truncated", what);
    if (nblocks > source_left(s) / (x->header64 ? 8 : 4) || (nblocks && bsize == 0) ||
        last > bsize)
        return xml_fail(x, origin, "%s: compressed header: %llu blocks of %llu bytes (last "
                                   "%llu) do not fit the data", what,
                        (unsigned long long)nblocks, (unsigned long long)bsize,
                        (unsigned long long)last);
    uint64_t total = nblocks ? (nblocks - 1) * bsize + (last ? last : bsize) : 0;
    if (nblocks && (nblocks - 1) > UINT64_MAX / (bsize ? bsize : 1))
        return xml_fail(x, origin, "%s: compressed size overflows", what);
    uint64_t *cs = vof_alloc(x->b, (size_t)nblocks, sizeof *cs, "block sizes");
    if (!cs)
        return DR_ERR_NOMEM;
    uint64_t csum = 0;
    for (uint64_t k = 0; k < nblocks; k++) {
        if (!read_header_word(x, s, &cs[k])) {
            free(cs);
            return xml_fail(x, origin, "%s: the compressed header is truncated", what);
        }
        csum += cs[k];
    }
    if (csum > source_left(s)) {
        free(cs);
        return xml_fail(x, origin, "%s: %llu compressed bytes declared, only %zu are there",
                        what, (unsigned long long)csum, source_left(s));
    }
    if (total > (uint64_t)SIZE_MAX / 2) {
        free(cs);
        return xml_fail(x, origin, "%s: %llu bytes declared", what, (unsigned long long)total);
    }
    *nbytes = (size_t)total;
    unsigned char *out = vof_alloc(x->b, *nbytes, 1, "bytes of array data");
    unsigned char *cbuf = NULL;
    dr_status st = out ? DR_OK : DR_ERR_NOMEM;
    size_t done = 0;
    for (uint64_t k = 0; k < nblocks && !st; k++) {
        size_t want = (size_t)(k + 1 == nblocks && last ? last : bsize);
        free(cbuf);
        if (!(cbuf = vof_alloc(x->b, (size_t)cs[k], 1, "compressed bytes"))) {
            st = DR_ERR_NOMEM;
            break;
        }
        vof_release(x->b, (size_t)cs[k], 1);
        if (!source_read(s, cbuf, (size_t)cs[k])) {
            st = xml_fail(x, origin, "%s: compressed block %llu is truncated", what,
                          (unsigned long long)k);
            break;
        }
        char where[600];
        snprintf(where, sizeof where, "%s: %s, block %llu", x->t.name, what,
                 (unsigned long long)k);
        st = vof_inflate_block(cbuf, (size_t)cs[k], out + done, want, where, x->b->err);
        done += want;
    }
    free(cbuf);
    free(cs);
    if (st) {
        free(out);
        return st;
    }
    *bytes = out;
    return DR_OK;
}

dr_status xml_decode(xml_file *x, const xml_array *a, const char *what, size_t expect,
                     double **out, size_t *count)
{
    *out = NULL;
    *count = 0;
    char type[32] = "", format[32] = "ascii";
    if (!xml_attr(x, a->tag, a->tag_end, "type", type, sizeof type))
        return xml_fail(x, a->tag, "%s: DataArray without a type", what);
    xml_attr(x, a->tag, a->tag_end, "format", format, sizeof format);
    const elem_type *et = find_type(type);
    if (!et)
        return xml_fail(x, a->tag, "%s: DataArray type \"%s\" is not supported", what, type);
    if (strcmp(format, "ascii") == 0)
        return decode_ascii(x, a, what, expect, out, count);
    source s;
    size_t origin = a->body;
    dr_status st = open_source(x, a, what, format, &s, &origin);
    if (st)
        return st;
    unsigned char *bytes = NULL;
    size_t nbytes = 0;
    uint64_t h;
    if (!read_header_word(x, &s, &h))
        return xml_fail(x, origin, "%s: the data ends inside its header", what);
    st = x->zlib ? read_zlib(x, &s, origin, what, h, &bytes, &nbytes)
                 : read_plain(x, &s, origin, what, h, &bytes, &nbytes);
    if (st)
        return st;
    size_t es = (size_t)et->size;
    if (nbytes % es) {
        free(bytes);
        return xml_fail(x, origin, "%s: %zu bytes is not a whole number of %s values", what,
                        nbytes, type);
    }
    size_t n = nbytes / es;
    if (expect && n != expect) {
        free(bytes);
        return xml_fail(x, origin, "%s: %zu values, expected %zu", what, n, expect);
    }
    double *v = vof_alloc(x->b, n, sizeof *v, what);
    if (!v) {
        free(bytes);
        return DR_ERR_NOMEM;
    }
    for (size_t i = 0; i < n; i++)
        v[i] = vof_load_number(bytes + i * es, et->size, et->is_float, et->is_signed,
                               x->big_endian);
    vof_release(x->b, nbytes, 1);
    free(bytes);
    *out = v;
    *count = n;
    return DR_OK;
}

dr_status xml_decode_ints(xml_file *x, const xml_array *a, const char *what, size_t expect,
                          int64_t **out, size_t *count)
{
    double *v;
    dr_status s = xml_decode(x, a, what, expect, &v, count);
    if (s)
        return s;
    int64_t *iv = (int64_t *)(void *)v; /* same size: convert in place */
    for (size_t i = 0; i < *count; i++) {
        double d = v[i];
        if (d != floor(d) || fabs(d) > 9.0e15) {
            free(v);
            return xml_fail(x, a->tag, "%s: value %zu (%g) is not an integer", what, i, d);
        }
        iv[i] = (int64_t)d;
    }
    *out = iv;
    return DR_OK;
}
