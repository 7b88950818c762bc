/* vof_codec.c — gzip (OpenFOAM's compressed files), zlib blocks (VTK's
 * vtkZLibDataCompressor) through zlib, base64 (VTK's binary format), and
 * the numbers of binary data in either byte order. */
#include <stdlib.h>
#include <string.h>
#include <zlib.h>

#include "vof_internal.h"

dr_status vof_gunzip(vof_budget *b, const unsigned char *data, size_t size,
                     unsigned char **out, size_t *out_size)
{
    *out = NULL;
    *out_size = 0;
    z_stream z;
    memset(&z, 0, sizeof z);
    if (inflateInit2(&z, 16 + MAX_WBITS) != Z_OK)
        return dr_error_set(b->err, DR_ERR_BACKEND, "%s: zlib: cannot start inflating", b->name);
    /* The size is not known in advance: grow by doubling, each step checked
     * against the budget (a gzip bomb stops at the limit). */
    size_t cap = size < (1u << 16) ? (1u << 16) : size * 4, used = 0;
    unsigned char *buf = vof_alloc(b, cap + 1, 1, "bytes of inflated data");
    if (!buf) {
        inflateEnd(&z);
        return DR_ERR_NOMEM;
    }
    z.next_in = (unsigned char *)(uintptr_t)data;
    dr_status s = DR_OK;
    size_t fed = 0;
    for (;;) {
        if (z.avail_in == 0 && fed < size) {
            size_t chunk = size - fed > (1u << 30) ? (1u << 30) : size - fed;
            z.next_in = (unsigned char *)(uintptr_t)(data + fed);
            z.avail_in = (uInt)chunk;
            fed += chunk;
        }
        if (used == cap) {
            size_t grow = cap;
            if ((s = vof_reserve(b, grow, 1, "bytes of inflated data")))
                break;
            unsigned char *n = realloc(buf, cap + grow + 1);
            if (!n) {
                s = dr_error_set(b->err, DR_ERR_NOMEM, "%s: out of memory inflating", b->name);
                break;
            }
            buf = n;
            cap += grow;
        }
        size_t room = cap - used > (1u << 30) ? (1u << 30) : cap - used;
        z.next_out = buf + used;
        z.avail_out = (uInt)room;
        int r = inflate(&z, Z_NO_FLUSH);
        used += room - z.avail_out;
        if (r == Z_STREAM_END)
            break;
        if (r == Z_BUF_ERROR && z.avail_in == 0 && fed >= size) {
            s = dr_error_set(b->err, DR_ERR_PARSE,
                             "%s: the gzip data is truncated (ends after %zu bytes)", b->name,
                             size);
            break;
        }
        if (r != Z_OK && r != Z_BUF_ERROR) {
            s = dr_error_set(b->err, DR_ERR_PARSE, "%s: bad gzip data near byte offset %zu: %s",
                             b->name, (size_t)(z.next_in - data), z.msg ? z.msg : "zlib error");
            break;
        }
    }
    inflateEnd(&z);
    if (s) {
        free(buf);
        return s;
    }
    /* Down to what the data holds, so the budget counts what stays (should
     * shrinking fail, the whole buffer stays counted: too much, never too
     * little). */
    unsigned char *fit = realloc(buf, used + 1);
    if (fit) {
        vof_release(b, cap - used, 1);
        buf = fit;
    }
    buf[used] = '\0';
    *out = buf;
    *out_size = used;
    return DR_OK;
}

dr_status vof_inflate_block(const unsigned char *in, size_t in_size, unsigned char *out,
                            size_t want, const char *where, dr_error *err)
{
    if (in_size > (size_t)UINT32_MAX || want > (size_t)UINT32_MAX)
        return dr_error_set(err, DR_ERR_UNSUPPORTED, "%s: a compressed block over 4 GiB", where);
    uLongf got = (uLongf)want;
    int r = uncompress(out, &got, in, (uLong)in_size);
    if (r != Z_OK || got != want)
        return dr_error_set(err, DR_ERR_PARSE,
                            "%s: a zlib block does not inflate to its declared %zu bytes (%s)",
                            where, want,
                            r == Z_OK ? "size differs"
                            : r == Z_BUF_ERROR ? "more data than declared"
                                               : "corrupt data");
    return DR_OK;
}

static int b64_value(char c)
{
    if (c >= 'A' && c <= 'Z')
        return c - 'A';
    if (c >= 'a' && c <= 'z')
        return c - 'a' + 26;
    if (c >= '0' && c <= '9')
        return c - '0' + 52;
    if (c == '+')
        return 62;
    if (c == '/')
        return 63;
    return -1;
}

/* Decodes the next quartet (skipping blanks) into s->carry. */
static int b64_quartet(vof_b64 *s)
{
    int v[4], got = 0, pad = 0;
    while (got < 4) {
        while (s->p < s->end && (*s->p == ' ' || *s->p == '\n' || *s->p == '\r' || *s->p == '\t'))
            s->p++;
        if (s->p >= s->end)
            return 0;
        char c = *s->p++;
        if (c == '=') {
            if (got < 2)
                return 0;
            pad++;
            v[got++] = 0;
            continue;
        }
        if (pad)
            return 0; /* data after padding inside one quartet */
        if ((v[got] = b64_value(c)) < 0)
            return 0;
        got++;
    }
    unsigned u = (unsigned)v[0] << 18 | (unsigned)v[1] << 12 | (unsigned)v[2] << 6 | (unsigned)v[3];
    s->carry[0] = (unsigned char)(u >> 16);
    s->carry[1] = (unsigned char)(u >> 8);
    s->carry[2] = (unsigned char)u;
    s->carry_n = 3 - pad;
    s->carry_at = 0;
    return 1;
}

int vof_b64_read(vof_b64 *s, unsigned char *out, size_t n)
{
    size_t k = 0;
    while (k < n) {
        if (s->carry_at >= s->carry_n) {
            /* Fast path: whole quartets straight into out. */
            while (n - k >= 3 && s->end - s->p >= 4) {
                int a = b64_value(s->p[0]), b2 = b64_value(s->p[1]), c = b64_value(s->p[2]),
                    d = b64_value(s->p[3]);
                if ((a | b2 | c | d) < 0)
                    break;
                unsigned u = (unsigned)a << 18 | (unsigned)b2 << 12 | (unsigned)c << 6 | (unsigned)d;
                out[k++] = (unsigned char)(u >> 16);
                out[k++] = (unsigned char)(u >> 8);
                out[k++] = (unsigned char)u;
                s->p += 4;
            }
            if (k == n)
                break;
            if (!b64_quartet(s))
                return 0;
        }
        while (k < n && s->carry_at < s->carry_n)
            out[k++] = s->carry[s->carry_at++];
    }
    return 1;
}

uint64_t vof_load_uint(const unsigned char *p, int size, int big_endian)
{
    uint64_t u = 0;
    for (int k = 0; k < size; k++)
        u |= (uint64_t)p[big_endian ? size - 1 - k : k] << (8 * k);
    return u;
}

double vof_load_number(const unsigned char *p, int size, int is_float, int is_signed,
                       int big_endian)
{
    uint64_t u = vof_load_uint(p, size, big_endian);
    if (is_float) {
        if (size == 4) {
            uint32_t v = (uint32_t)u;
            float f;
            memcpy(&f, &v, sizeof f);
            return (double)f;
        }
        double d;
        memcpy(&d, &u, sizeof d);
        return d;
    }
    if (!is_signed)
        return (double)u;
    /* Sign-extend from size bytes: shift the sign bit to bit 63 and back. */
    int shift = 64 - 8 * size;
    return (double)((int64_t)(u << shift) >> shift);
}
