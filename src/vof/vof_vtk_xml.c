/* vof_vtk_xml.c — VTK XML files: ImageData (.vti), RectilinearGrid (.vtr),
 * UnstructuredGrid (.vtu), one Piece. DataArrays in ascii, inline base64
 * ("binary") or appended (raw or base64) form, plain or compressed with
 * vtkZLibDataCompressor; header_type UInt32 or UInt64; either byte order.
 *
 * The XML is scanned by a small tokenizer of our own, not a general XML
 * library: raw appended data is not well-formed XML (binary bytes after
 * `<AppendedData encoding="raw">_`), and a VTK file uses only elements,
 * attributes, comments and the <?xml?> declaration. */
#include <ctype.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "vof_internal.h"

enum { MAX_ARRAYS = 1024 };

typedef struct xarray {
    int section; /* S_POINTS, ... */
    size_t tag, tag_end; /* the start tag's text (for attributes) */
    size_t body, body_end;
} xarray;

enum { S_OTHER, S_POINTS, S_CELLS, S_CELLDATA, S_COORDS };

typedef struct xr {
    const char *name;
    const unsigned char *d;
    size_t size;
    vof_budget *b;
    size_t file_tag, file_tag_end; /* <VTKFile ...> */
    size_t grid_tag, grid_tag_end; /* <ImageData ...> etc. */
    size_t piece_tag, piece_tag_end;
    int pieces;
    int grid; /* 1 image, 2 rectilinear, 3 unstructured */
    int has_appended, appended_b64;
    size_t appended; /* first byte after '_' */
    size_t appended_end;
    xarray arrays[MAX_ARRAYS];
    size_t array_count;
    int header64, big_endian, zlib;
} xr;

static dr_status xfail(xr *x, size_t at, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    dr_status st = vof_fail_at(x->b->err, x->name, x->d, x->size, at, fmt, ap);
    va_end(ap);
    return st;
}

static size_t find(const xr *x, size_t from, const char *s)
{
    size_t n = strlen(s);
    for (size_t i = from; i + n <= x->size; i++)
        if (x->d[i] == (unsigned char)s[0] && memcmp(x->d + i, s, n) == 0)
            return i;
    return x->size;
}

/* The value of attribute `key` in the tag text [tag, end): 1 if found. */
static int attr(const xr *x, size_t tag, size_t end, const char *key, char *buf, size_t cap)
{
    size_t kn = strlen(key);
    for (size_t i = tag; i + kn + 2 < end; i++) {
        if (!isspace(x->d[i]) || memcmp(x->d + i + 1, key, kn) != 0)
            continue;
        size_t p = i + 1 + kn;
        while (p < end && isspace(x->d[p]))
            p++;
        if (p >= end || x->d[p] != '=')
            continue;
        p++;
        while (p < end && isspace(x->d[p]))
            p++;
        if (p >= end || (x->d[p] != '"' && x->d[p] != '\''))
            continue;
        unsigned char q = x->d[p++];
        size_t n = 0;
        while (p < end && x->d[p] != q) {
            if (n + 1 < cap)
                buf[n++] = (char)x->d[p];
            p++;
        }
        buf[n] = '\0';
        return p < end;
    }
    return 0;
}

static int tag_is(const xr *x, size_t p, const char *name)
{
    size_t n = strlen(name);
    return p + n < x->size && memcmp(x->d + p, name, n) == 0 &&
           (isspace(x->d[p + n]) || x->d[p + n] == '>' || x->d[p + n] == '/');
}

/* One pass over the elements up to <AppendedData>. */
static dr_status scan(xr *x)
{
    int section = S_OTHER, depth = 0, in_array = 0;
    size_t p = 0;
    while (p < x->size) {
        size_t lt = p;
        while (lt < x->size && x->d[lt] != '<')
            lt++;
        if (lt >= x->size)
            break;
        if (lt + 3 < x->size && memcmp(x->d + lt, "<!--", 4) == 0) {
            size_t e = find(x, lt + 4, "-->");
            if (e >= x->size)
                return xfail(x, lt, "a comment is not closed with -->");
            p = e + 3;
            continue;
        }
        if (lt + 1 < x->size && x->d[lt + 1] == '?') {
            size_t e = find(x, lt + 2, "?>");
            if (e >= x->size)
                return xfail(x, lt, "<? is not closed with ?>");
            p = e + 2;
            continue;
        }
        size_t gt = lt + 1;
        unsigned char q = 0;
        while (gt < x->size && (q || x->d[gt] != '>')) {
            if (!q && (x->d[gt] == '"' || x->d[gt] == '\''))
                q = x->d[gt];
            else if (q && x->d[gt] == q)
                q = 0;
            gt++;
        }
        if (gt >= x->size)
            return xfail(x, lt, "a tag is not closed with '>'");
        int closing = x->d[lt + 1] == '/';
        int empty = x->d[gt - 1] == '/';
        size_t nm = lt + 1 + (size_t)closing;
        if (closing) {
            depth--;
            if (tag_is(x, nm, "DataArray")) {
                if (!in_array)
                    return xfail(x, lt, "</DataArray> without <DataArray>");
                x->arrays[x->array_count - 1].body_end = lt;
                in_array = 0;
            } else if (tag_is(x, nm, "Points") || tag_is(x, nm, "Cells") ||
                       tag_is(x, nm, "CellData") || tag_is(x, nm, "Coordinates")) {
                section = S_OTHER;
            }
            if (depth < 0)
                return xfail(x, lt, "a closing tag without its opening tag");
            p = gt + 1;
            continue;
        }
        if (in_array)
            return xfail(x, lt, "an element inside a DataArray");
        if (!empty)
            depth++;
        if (depth > 64)
            return xfail(x, lt, "elements nested more than 64 deep");
        if (tag_is(x, nm, "VTKFile")) {
            x->file_tag = lt;
            x->file_tag_end = gt;
        } else if (tag_is(x, nm, "ImageData") || tag_is(x, nm, "RectilinearGrid") ||
                   tag_is(x, nm, "UnstructuredGrid")) {
            x->grid = x->d[nm] == 'I' ? 1 : x->d[nm] == 'R' ? 2 : 3;
            x->grid_tag = lt;
            x->grid_tag_end = gt;
        } else if (tag_is(x, nm, "Piece")) {
            x->pieces++;
            x->piece_tag = lt;
            x->piece_tag_end = gt;
        } else if (tag_is(x, nm, "Points")) {
            section = S_POINTS;
        } else if (tag_is(x, nm, "Cells")) {
            section = S_CELLS;
        } else if (tag_is(x, nm, "CellData")) {
            section = S_CELLDATA;
        } else if (tag_is(x, nm, "Coordinates")) {
            section = S_COORDS;
        } else if (tag_is(x, nm, "DataArray")) {
            if (x->array_count == MAX_ARRAYS)
                return xfail(x, lt, "more than %d DataArrays", MAX_ARRAYS);
            xarray *a = &x->arrays[x->array_count++];
            a->section = section;
            a->tag = lt;
            a->tag_end = gt;
            a->body = a->body_end = gt + 1;
            in_array = !empty;
        } else if (tag_is(x, nm, "AppendedData")) {
            char enc[32] = "raw";
            attr(x, lt, gt, "encoding", enc, sizeof enc);
            x->appended_b64 = strcmp(enc, "base64") == 0;
            if (!x->appended_b64 && strcmp(enc, "raw") != 0)
                return xfail(x, lt, "AppendedData encoding \"%s\" (raw or base64)", enc);
            size_t u = gt + 1;
            while (u < x->size && x->d[u] != '_')
                u++;
            if (u >= x->size)
                return xfail(x, gt, "AppendedData: no '_' before the data");
            x->has_appended = 1;
            x->appended = u + 1;
            /* Raw data may hold any byte: its end is the last </AppendedData>. */
            size_t e = x->size;
            for (size_t i = x->size; i-- > x->appended;)
                if (x->d[i] == '<' && i + 15 <= x->size && memcmp(x->d + i, "</AppendedData>", 15) == 0) {
                    e = i;
                    break;
                }
            x->appended_end = e;
            return DR_OK;
        }
        p = gt + 1;
    }
    if (in_array)
        return xfail(x, x->size, "a DataArray is not closed");
    return DR_OK;
}

/* --- DataArray decoding ---------------------------------------------------- */

typedef struct src {
    int b64;
    const unsigned char *p;
    size_t left; /* raw */
    vof_b64 s;
} src;

static int src_read(src *s, unsigned char *out, size_t n)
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

static size_t src_left(const src *s)
{
    return s->b64 ? (size_t)(s->s.end - s->s.p) / 4 * 3 + 3 : s->left;
}

static int elem_size(const char *type, int *is_float, int *is_signed)
{
    static const struct {
        const char *n;
        int size, fl, sg;
    } t[] = {{"Int8", 1, 0, 1},    {"UInt8", 1, 0, 0},   {"Int16", 2, 0, 1},   {"UInt16", 2, 0, 0},
             {"Int32", 4, 0, 1},   {"UInt32", 4, 0, 0},  {"Int64", 8, 0, 1},   {"UInt64", 8, 0, 0},
             {"Float32", 4, 1, 1}, {"Float64", 8, 1, 1}, {"Char", 1, 0, 1},    {"UChar", 1, 0, 0}};
    for (size_t i = 0; i < sizeof t / sizeof t[0]; i++)
        if (strcmp(t[i].n, type) == 0) {
            *is_float = t[i].fl;
            *is_signed = t[i].sg;
            return t[i].size;
        }
    return 0;
}

static double load_elem(const unsigned char *p, int size, int fl, int sg, int big)
{
    uint64_t u = 0;
    for (int k = 0; k < size; k++)
        u |= (uint64_t)p[big ? size - 1 - k : k] << (8 * k);
    if (fl) {
        if (size == 4) {
            uint32_t v = (uint32_t)u;
            float f;
            memcpy(&f, &v, 4);
            return (double)f;
        }
        double d;
        memcpy(&d, &u, 8);
        return d;
    }
    if (!sg)
        return (double)u;
    int shift = 64 - 8 * size;
    return (double)((int64_t)(u << shift) >> shift);
}

static int read_header_word(xr *x, src *s, uint64_t *out)
{
    unsigned char b[8];
    int n = x->header64 ? 8 : 4;
    if (!src_read(s, b, (size_t)n))
        return 0;
    uint64_t u = 0;
    for (int k = 0; k < n; k++)
        u |= (uint64_t)b[x->big_endian ? n - 1 - k : k] << (8 * k);
    *out = u;
    return 1;
}

/* Decodes array a into a malloc'ed double array; *count values. expect: the
 * number of values wanted, or 0 for "whatever is there" (checked by the
 * caller). */
static dr_status decode(xr *x, const xarray *a, const char *what, size_t expect, double **out,
                        size_t *count)
{
    *out = NULL;
    *count = 0;
    char type[32] = "", format[32] = "ascii", offs[32] = "";
    if (!attr(x, a->tag, a->tag_end, "type", type, sizeof type))
        return xfail(x, a->tag, "%s: DataArray without a type", what);
    attr(x, a->tag, a->tag_end, "format", format, sizeof format);
    int fl, sg, es = elem_size(type, &fl, &sg);
    if (!es)
        return xfail(x, a->tag, "%s: DataArray type \"%s\" is not supported", what, type);
    if (strcmp(format, "ascii") == 0) {
        /* Count first, then parse: the count is known before allocating. */
        size_t n = 0;
        const unsigned char *p = x->d + a->body, *e = x->d + a->body_end;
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
            return xfail(x, a->body, "%s: %zu values, expected %zu", what, n, expect);
        double *v = vof_alloc(x->b, n, sizeof *v, what);
        if (!v)
            return DR_ERR_NOMEM;
        p = x->d + a->body;
        for (size_t i = 0; i < n; i++) {
            while (isspace(*p))
                p++;
            char *end;
            v[i] = strtod((const char *)p, &end);
            if ((const unsigned char *)end == p || (end[0] && !isspace((unsigned char)end[0]) && end[0] != '<')) {
                free(v);
                return xfail(x, (size_t)(p - x->d), "%s: value %zu is not a number", what, i);
            }
            p = (const unsigned char *)end;
        }
        *out = v;
        *count = n;
        return DR_OK;
    }
    src s;
    memset(&s, 0, sizeof s);
    size_t origin;
    if (strcmp(format, "binary") == 0) {
        s.b64 = 1;
        s.s.p = (const char *)x->d + a->body;
        s.s.end = (const char *)x->d + a->body_end;
        origin = a->body;
    } else if (strcmp(format, "appended") == 0) {
        if (!x->has_appended)
            return xfail(x, a->tag, "%s: format appended but the file has no AppendedData", what);
        if (!attr(x, a->tag, a->tag_end, "offset", offs, sizeof offs))
            return xfail(x, a->tag, "%s: appended DataArray without an offset", what);
        char *end;
        unsigned long long off = strtoull(offs, &end, 10);
        if (*end || offs[0] == '-' || off > x->appended_end - x->appended)
            return xfail(x, a->tag, "%s: offset %s is past the appended data (%zu bytes)", what,
                         offs, x->appended_end - x->appended);
        origin = x->appended + (size_t)off;
        if (x->appended_b64) {
            s.b64 = 1;
            s.s.p = (const char *)x->d + origin;
            s.s.end = (const char *)x->d + x->appended_end;
        } else {
            s.p = x->d + origin;
            s.left = x->appended_end - origin;
        }
    } else {
        return xfail(x, a->tag, "%s: format \"%s\" (ascii, binary or appended)", what, format);
    }
    unsigned char *bytes = NULL;
    size_t nbytes = 0;
    uint64_t h;
    if (!read_header_word(x, &s, &h))
        return xfail(x, origin, "%s: the data ends inside its header", what);
    if (!x->zlib) {
        if (h > src_left(&s))
            return xfail(x, origin, "%s: header declares %llu bytes, only %zu are there", what,
                         (unsigned long long)h, src_left(&s));
        nbytes = (size_t)h;
        if (!(bytes = vof_alloc(x->b, nbytes, 1, "bytes of array data")))
            return DR_ERR_NOMEM;
        if (!src_read(&s, bytes, nbytes)) {
            free(bytes);
            return xfail(x, origin, "%s: the data is shorter than its header says (%zu bytes) or "
                                    "not valid base64", what, nbytes);
        }
    } else {
        uint64_t nblocks = h, bsize, last;
        if (!read_header_word(x, &s, &bsize) || !read_header_word(x, &s, &last))
            return xfail(x, origin, "%s: the compressed header is truncated", what);
        if (nblocks > src_left(&s) / (x->header64 ? 8 : 4) || (nblocks && bsize == 0) ||
            last > bsize)
            return xfail(x, origin, "%s: compressed header: %llu blocks of %llu bytes (last "
                                    "%llu) do not fit the data", what,
                         (unsigned long long)nblocks, (unsigned long long)bsize,
                         (unsigned long long)last);
        uint64_t total = nblocks ? (nblocks - 1) * bsize + (last ? last : bsize) : 0;
        if (nblocks && (nblocks - 1) > UINT64_MAX / (bsize ? bsize : 1))
            return xfail(x, origin, "%s: compressed size overflows", what);
        uint64_t *cs = vof_alloc(x->b, (size_t)nblocks, sizeof *cs, "block sizes");
        if (!cs)
            return DR_ERR_NOMEM;
        uint64_t csum = 0;
        for (uint64_t k = 0; k < nblocks; k++) {
            if (!read_header_word(x, &s, &cs[k])) {
                free(cs);
                return xfail(x, origin, "%s: the compressed header is truncated", what);
            }
            csum += cs[k];
        }
        if (csum > src_left(&s)) {
            free(cs);
            return xfail(x, origin, "%s: %llu compressed bytes declared, only %zu are there",
                         what, (unsigned long long)csum, src_left(&s));
        }
        if (total > (uint64_t)SIZE_MAX / 2) {
            free(cs);
            return xfail(x, origin, "%s: %llu bytes declared", what, (unsigned long long)total);
        }
        nbytes = (size_t)total;
        bytes = vof_alloc(x->b, nbytes, 1, "bytes of array data");
        unsigned char *tmp = bytes ? vof_alloc(x->b, (size_t)bsize + 64, 1, "bytes of a block")
                                   : NULL;
        unsigned char *cbuf = NULL;
        dr_status st = DR_OK;
        if (!bytes || !tmp)
            st = DR_ERR_NOMEM;
        size_t done = 0;
        for (uint64_t k = 0; k < nblocks && !st; k++) {
            size_t want = (size_t)(k + 1 == nblocks && last ? last : bsize);
            free(cbuf);
            if (!(cbuf = vof_alloc(x->b, (size_t)cs[k], 1, "compressed bytes"))) {
                st = DR_ERR_NOMEM;
                break;
            }
            vof_release(x->b, (size_t)cs[k], 1);
            if (!src_read(&s, cbuf, (size_t)cs[k])) {
                st = xfail(x, origin, "%s: compressed block %llu is truncated", what,
                           (unsigned long long)k);
                break;
            }
            char where[600];
            snprintf(where, sizeof where, "%s: %s, block %llu", x->name, what, (unsigned long long)k);
            st = vof_inflate_block(cbuf, (size_t)cs[k], bytes + done, want, where, x->b->err);
            done += want;
        }
        free(cbuf);
        free(tmp);
        free(cs);
        if (st) {
            free(bytes);
            return st;
        }
    }
    if (nbytes % (size_t)es) {
        free(bytes);
        return xfail(x, origin, "%s: %zu bytes is not a whole number of %s values", what, nbytes,
                     type);
    }
    size_t n = nbytes / (size_t)es;
    if (expect && n != expect) {
        free(bytes);
        return xfail(x, origin, "%s: %zu values, expected %zu", what, n, expect);
    }
    double *v = vof_alloc(x->b, n, sizeof *v, what);
    if (!v) {
        free(bytes);
        return DR_ERR_NOMEM;
    }
    for (size_t i = 0; i < n; i++)
        v[i] = load_elem(bytes + i * (size_t)es, es, fl, sg, x->big_endian);
    vof_release(x->b, nbytes, 1);
    free(bytes);
    *out = v;
    *count = n;
    return DR_OK;
}

static dr_status decode_ints(xr *x, const xarray *a, const char *what, size_t expect,
                             int64_t **out, size_t *count)
{
    double *v;
    dr_status s = decode(x, a, what, expect, &v, count);
    if (s)
        return s;
    int64_t *iv = (int64_t *)(void *)v; /* same size: convert in place */
    for (size_t i = 0; i < *count; i++) {
        double d = v[i];
        if (d != floor(d) || fabs(d) > 9.0e15) {
            free(v);
            return xfail(x, a->tag, "%s: value %zu (%g) is not an integer", what, i, d);
        }
        iv[i] = (int64_t)d;
    }
    *out = iv;
    return DR_OK;
}

static const xarray *named(xr *x, int section, const char *name)
{
    char buf[128];
    for (size_t i = 0; i < x->array_count; i++)
        if (x->arrays[i].section == section &&
            attr(x, x->arrays[i].tag, x->arrays[i].tag_end, "Name", buf, sizeof buf) &&
            strcmp(buf, name) == 0)
            return &x->arrays[i];
    return NULL;
}

static int six_ints(const char *s, long long v[6])
{
    return sscanf(s, "%lld %lld %lld %lld %lld %lld", &v[0], &v[1], &v[2], &v[3], &v[4], &v[5]) == 6;
}

static int three_reals(const char *s, double v[3])
{
    return sscanf(s, "%lf %lf %lf", &v[0], &v[1], &v[2]) == 3 && isfinite(v[0]) &&
           isfinite(v[1]) && isfinite(v[2]);
}

static dr_status structured(xr *x, dr_vof_field *f)
{
    char buf[256];
    long long ext[6];
    if (!attr(x, x->grid_tag, x->grid_tag_end, "WholeExtent", buf, sizeof buf) || !six_ints(buf, ext))
        return xfail(x, x->grid_tag, "WholeExtent: expected six integers");
    size_t cells = 1;
    for (int a = 0; a < 3; a++) {
        long long d = ext[2 * a + 1] - ext[2 * a];
        if (d < 1 || d > (1 << 24))
            return dr_error_set(x->b->err, DR_ERR_UNSUPPORTED,
                                "%s: WholeExtent spans %lld cells along %c (a 2-D grid has no cell "
                                "volumes; at most 2^24)", x->name, d, "xyz"[a]);
        f->dims[a] = (size_t)d;
        if (cells > DR_VOF_DEFAULT_MAX_CELLS / (size_t)d)
            return xfail(x, x->grid_tag, "more than %zu cells", DR_VOF_DEFAULT_MAX_CELLS);
        cells *= (size_t)d;
    }
    f->n = cells;
    if (x->grid == 1) {
        double org[3] = {0, 0, 0}, sp[3] = {1, 1, 1};
        if (attr(x, x->grid_tag, x->grid_tag_end, "Origin", buf, sizeof buf) && !three_reals(buf, org))
            return xfail(x, x->grid_tag, "Origin: expected three finite numbers");
        if (attr(x, x->grid_tag, x->grid_tag_end, "Spacing", buf, sizeof buf) &&
            (!three_reals(buf, sp) || !(sp[0] > 0 && sp[1] > 0 && sp[2] > 0)))
            return xfail(x, x->grid_tag, "Spacing: expected three finite numbers > 0");
        if (attr(x, x->grid_tag, x->grid_tag_end, "Direction", buf, sizeof buf)) {
            double m[9];
            if (sscanf(buf, "%lf %lf %lf %lf %lf %lf %lf %lf %lf", &m[0], &m[1], &m[2], &m[3], &m[4],
                       &m[5], &m[6], &m[7], &m[8]) != 9 ||
                m[0] != 1 || m[4] != 1 || m[8] != 1 || m[1] != 0 || m[2] != 0 || m[3] != 0 ||
                m[5] != 0 || m[6] != 0 || m[7] != 0)
                return dr_error_set(x->b->err, DR_ERR_UNSUPPORTED,
                                    "%s: ImageData Direction \"%s\": only the identity is supported",
                                    x->name, buf);
        }
        f->kind = VOF_REGULAR;
        for (int a = 0; a < 3; a++) {
            if (!(f->coords[a] = vof_alloc(x->b, f->dims[a] + 1, sizeof(double), "coordinates")))
                return DR_ERR_NOMEM;
            for (size_t k = 0; k <= f->dims[a]; k++)
                f->coords[a][k] = org[a] + (double)(ext[2 * a] + (long long)k) * sp[a];
        }
        return DR_OK;
    }
    f->kind = VOF_RECTILINEAR;
    size_t k = 0;
    for (size_t i = 0; i < x->array_count && k < 3; i++) {
        if (x->arrays[i].section != S_COORDS)
            continue;
        size_t n;
        static const char *const what[3] = {"x coordinates", "y coordinates", "z coordinates"};
        dr_status s = decode(x, &x->arrays[i], what[k], f->dims[k] + 1, &f->coords[k], &n);
        if (s)
            return s;
        for (size_t j = 0; j <= f->dims[k]; j++)
            if (!isfinite(f->coords[k][j]) || (j && !(f->coords[k][j] > f->coords[k][j - 1])))
                return xfail(x, x->arrays[i].tag, "%s must be finite and increasing (value %zu)",
                             what[k], j);
        k++;
    }
    if (k != 3)
        return xfail(x, x->grid_tag, "RectilinearGrid: Coordinates must hold 3 DataArrays");
    return DR_OK;
}

static dr_status unstructured(xr *x, dr_vof_field *f)
{
    char buf[64];
    unsigned long long np = 0, nc = 0;
    if (!attr(x, x->piece_tag, x->piece_tag_end, "NumberOfPoints", buf, sizeof buf) ||
        sscanf(buf, "%llu", &np) != 1 ||
        !attr(x, x->piece_tag, x->piece_tag_end, "NumberOfCells", buf, sizeof buf) ||
        sscanf(buf, "%llu", &nc) != 1)
        return xfail(x, x->piece_tag, "Piece: NumberOfPoints and NumberOfCells are required");
    if (nc == 0 || nc > DR_VOF_DEFAULT_MAX_CELLS || np > x->size || nc > x->size)
        return xfail(x, x->piece_tag, "Piece: %llu cells, %llu points do not fit a %zu-byte file",
                     nc, np, x->size);
    const xarray *pa = NULL;
    for (size_t i = 0; i < x->array_count && !pa; i++)
        if (x->arrays[i].section == S_POINTS)
            pa = &x->arrays[i];
    const xarray *ca = named(x, S_CELLS, "connectivity"), *oa = named(x, S_CELLS, "offsets"),
                 *ta = named(x, S_CELLS, "types"), *fa = named(x, S_CELLS, "faces"),
                 *foa = named(x, S_CELLS, "faceoffsets");
    if (!pa || !ca || !oa || !ta)
        return xfail(x, x->piece_tag, "UnstructuredGrid needs Points and the Cells arrays "
                                      "connectivity, offsets and types");
    double *pts = NULL;
    int64_t *conn = NULL, *off = NULL, *types = NULL, *faces = NULL, *foff = NULL;
    uint8_t *t8 = NULL;
    size_t n, n_conn = 0, n_faces = 0;
    dr_status s;
    if ((s = decode(x, pa, "points", 3 * (size_t)np, &pts, &n)) ||
        (s = decode_ints(x, ca, "connectivity", 0, &conn, &n_conn)) ||
        (s = decode_ints(x, oa, "offsets", (size_t)nc, &off, &n)) ||
        (s = decode_ints(x, ta, "types", (size_t)nc, &types, &n)))
        goto done;
    if (fa && foa && ((s = decode_ints(x, fa, "faces", 0, &faces, &n_faces)) ||
                      (s = decode_ints(x, foa, "faceoffsets", (size_t)nc, &foff, &n))))
        goto done;
    if (!(t8 = vof_alloc(x->b, (size_t)nc, 1, "cell types"))) {
        s = DR_ERR_NOMEM;
        goto done;
    }
    for (size_t i = 0; i < nc; i++)
        t8[i] = (uint8_t)(types[i] >= 0 && types[i] < 256 ? types[i] : 0);
    for (size_t i = 0; i < 3 * np; i++)
        if (!isfinite(pts[i])) {
            s = xfail(x, pa->tag, "point %zu is not finite", i / 3);
            goto done;
        }
    vof_vtk_cells c = {(size_t)np, pts, (size_t)nc, conn, n_conn, off, t8, faces, n_faces, foff};
    s = vof_build_vtk_cells(x->name, &c, x->b, f);
done:
    free(pts);
    free(conn);
    free(off);
    free(types);
    free(faces);
    free(foff);
    free(t8);
    return s;
}

dr_status vof_read_vtk_xml(const char *name, const unsigned char *bytes, size_t size,
                           const dr_vof_read_desc *desc, vof_budget *b, dr_vof_field **out)
{
    xr *x = calloc(1, sizeof *x);
    if (!x)
        return dr_error_set(b->err, DR_ERR_NOMEM, "%s: out of memory", name);
    x->name = name;
    x->d = bytes;
    x->size = size;
    x->b = b;
    dr_vof_field *f = NULL;
    dr_status s = scan(x);
    char buf[128];
    if (s)
        goto done;
    if (!x->file_tag_end) {
        s = xfail(x, 0, "no <VTKFile> element");
        goto done;
    }
    if (attr(x, x->file_tag, x->file_tag_end, "type", buf, sizeof buf) &&
        strcmp(buf, "vtkMultiBlockDataSet") == 0) {
        s = dr_error_set(b->err, DR_ERR_UNSUPPORTED,
                         "%s: a multiblock file (.vtm) names other files; read it by its path", name);
        goto done;
    }
    if (!x->grid) {
        s = dr_error_set(b->err, DR_ERR_UNSUPPORTED,
                         "%s: the VTKFile type \"%s\" is not supported (ImageData, "
                         "RectilinearGrid, UnstructuredGrid are)", name, buf);
        goto done;
    }
    if (x->pieces != 1) {
        s = dr_error_set(b->err, DR_ERR_UNSUPPORTED, "%s: %d pieces; only files of one piece are "
                                                     "read", name, x->pieces);
        goto done;
    }
    if (attr(x, x->file_tag, x->file_tag_end, "byte_order", buf, sizeof buf))
        x->big_endian = strcmp(buf, "BigEndian") == 0;
    if (attr(x, x->file_tag, x->file_tag_end, "header_type", buf, sizeof buf)) {
        if (strcmp(buf, "UInt64") == 0)
            x->header64 = 1;
        else if (strcmp(buf, "UInt32") != 0) {
            s = xfail(x, x->file_tag, "header_type \"%s\" (UInt32 or UInt64)", buf);
            goto done;
        }
    }
    if (attr(x, x->file_tag, x->file_tag_end, "compressor", buf, sizeof buf) && buf[0]) {
        if (strcmp(buf, "vtkZLibDataCompressor") != 0) {
            s = dr_error_set(b->err, DR_ERR_UNSUPPORTED,
                             "%s: compressor %s is not supported (vtkZLibDataCompressor is)", name,
                             buf);
            goto done;
        }
        x->zlib = 1;
    }
    /* The cell array first: its name decides the field's name. */
    const char *names[MAX_ARRAYS];
    char store[64][128];
    size_t idx[64], n_names = 0;
    for (size_t i = 0; i < x->array_count && n_names < 64; i++)
        if (x->arrays[i].section == S_CELLDATA &&
            attr(x, x->arrays[i].tag, x->arrays[i].tag_end, "Name", store[n_names], sizeof store[0])) {
            names[n_names] = store[n_names];
            idx[n_names++] = i;
        }
    int pick = vof_pick_array(name, names, n_names, desc->field, b->err);
    if (pick < 0) {
        s = DR_ERR_INVALID;
        goto done;
    }
    const xarray *fa = &x->arrays[idx[pick]];
    if (attr(x, fa->tag, fa->tag_end, "NumberOfComponents", buf, sizeof buf) && strcmp(buf, "1") != 0) {
        s = dr_error_set(b->err, DR_ERR_INVALID, "%s: cell array \"%s\" has %s components (a "
                                                 "volume fraction has 1)", name, names[pick], buf);
        goto done;
    }
    if (!(f = vof_field_new(name, names[pick], "", b->err))) {
        s = DR_ERR_NOMEM;
        goto done;
    }
    if ((s = x->grid == 3 ? unstructured(x, f) : structured(x, f)))
        goto done;
    size_t max_cells = desc->max_cells ? desc->max_cells : DR_VOF_DEFAULT_MAX_CELLS;
    if (f->n > max_cells) {
        s = dr_error_set(b->err, DR_ERR_NOMEM, "%s: %zu cells exceed the limit of %zu (max_cells)",
                         name, f->n, max_cells);
        goto done;
    }
    size_t n;
    if ((s = decode(x, fa, names[pick], 0, &f->alpha, &n)))
        goto done;
    if (n != f->n) {
        s = dr_error_set(b->err, DR_ERR_INVALID,
                         "%s: cell array \"%s\" has %zu values but the grid has %zu cells", name,
                         names[pick], n, f->n);
        goto done;
    }
    if ((s = vof_check_alpha(f, name, b->err)))
        goto done;
    f->bytes = b->used;
done:
    free(x);
    if (s) {
        dr_vof_field_destroy(f);
        return s;
    }
    *out = f;
    return DR_OK;
}
