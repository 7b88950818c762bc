/* test_exr_header_sizes.c — the header walk that guards OpenImageIO's EXR
 * reader (src/io/exr_header_sizes.h), on headers written here byte by
 * byte: an attribute whose value ends exactly at the end of the file
 * passes, one byte more is refused with the attribute's name, byte offset
 * and sizes; a negative size, a name longer than OpenEXR allows, a header
 * without its end and a file cut inside a size are refused; every header of a multi-part file is walked (a bad
 * attribute in the second part is found) and a single-part file stops at
 * its first empty name (what follows is pixel data, not attributes). */
#include "../harness.h"
#include "exr_header_sizes.h"
#include "io_test_util.h"

#include <string.h>

typedef struct bytes {
    unsigned char b[1024];
    size_t n;
} bytes;

static void put(bytes *x, const void *p, size_t n)
{
    memcpy(x->b + x->n, p, n);
    x->n += n;
}

static void put_str(bytes *x, const char *s)
{
    put(x, s, strlen(s) + 1);
}

static void put_i32(bytes *x, int32_t v)
{
    uint32_t u = (uint32_t)v;
    unsigned char le[4] = {(unsigned char)u, (unsigned char)(u >> 8), (unsigned char)(u >> 16),
                           (unsigned char)(u >> 24)};
    put(x, le, 4);
}

static void start(bytes *x, uint32_t flags)
{
    x->n = 0;
    const unsigned char magic[4] = {0x76, 0x2f, 0x31, 0x01};
    put(x, magic, 4);
    put_i32(x, (int32_t)(2u | flags));
}

/* An attribute with `size` declared and `value_bytes` of value written. */
static void attribute(bytes *x, const char *name, const char *type, int32_t size,
                      size_t value_bytes)
{
    put_str(x, name);
    put_str(x, type);
    put_i32(x, size);
    memset(x->b + x->n, 'v', value_bytes);
    x->n += value_bytes;
}

static dr_status check(const char *dir, const bytes *x, dr_error *err)
{
    char path[4200];
    tu_join(path, sizeof path, dir, "h.exr");
    FILE *f = fopen(path, "wb");
    if (!f || fwrite(x->b, 1, x->n, f) != x->n || fclose(f) != 0) {
        perror(path);
        exit(EXIT_FAILURE);
    }
    dr_error_clear(err);
    return dr_exr_check_header_sizes(path, err);
}

static void expect(const char *dir, const char *what, const bytes *x, dr_status want,
                   const char *needle)
{
    dr_error err;
    dr_status st = check(dir, x, &err);
    printf("%-36s %s %s\n", what, dr_status_name(st), err.message);
    th_check(st == want && (!needle || strstr(err.message, needle)), "%s: %s \"%s\"", what,
             dr_status_name(st), err.message);
}

int main(void)
{
    char dir[4096];
    tu_make_dir(dir, sizeof dir, "exr-header");
    bytes x;

    /* The value of the last attribute ends where the header's NUL is, the
     * last byte of the file. */
    start(&x, 0);
    attribute(&x, "compression", "compression", 1, 1);
    attribute(&x, "comment", "string", 5, 5);
    put(&x, "", 1);
    expect(dir, "value up to the header's end", &x, DR_OK, NULL);

    /* The same without that NUL: the file ends inside the header. */
    x.n--;
    expect(dir, "header without its end", &x, DR_ERR_PARSE,
           "byte offset 61: the file ends inside the header");

    /* "comment" starts at byte 8 + 12 + 12 + 4 + 1 = 37; its size field
     * ends at 37 + 8 + 7 + 4 = 56, and the file 4 bytes later. */
    start(&x, 0);
    attribute(&x, "compression", "compression", 1, 1);
    attribute(&x, "comment", "string", 5, 4);
    expect(dir, "one byte past the end", &x, DR_ERR_PARSE,
           "byte offset 37: attribute \"comment\" declares 5 bytes, but only 4 are left");

    start(&x, 0);
    attribute(&x, "big", "string", 721420301, 8);
    expect(dir, "721 MB in a small file", &x, DR_ERR_PARSE,
           "attribute \"big\" declares 721420301 bytes, but only 8 are left");

    start(&x, 0);
    attribute(&x, "neg", "string", -4, 8);
    expect(dir, "negative size", &x, DR_ERR_PARSE, "attribute \"neg\" declares -4 bytes");

    start(&x, 0);
    memset(x.b + x.n, 'n', 300);
    x.n += 300;
    expect(dir, "name of 300 bytes", &x, DR_ERR_PARSE,
           "byte offset 8: an attribute name longer than 255 bytes");

    start(&x, 0);
    put_str(&x, "cut");
    put_str(&x, "string");
    put(&x, "\x01\x00", 2);
    expect(dir, "file cut inside a size", &x, DR_ERR_PARSE,
           "attribute \"cut\": the file ends inside its type or size");

    /* Single part: an empty name ends the header; the bytes after it are
     * the offset table and pixels, whatever they look like. */
    start(&x, 0);
    attribute(&x, "a", "int", 4, 4);
    put(&x, "", 1);
    attribute(&x, "junk", "string", 1000000, 0);
    expect(dir, "single part stops at its end", &x, DR_OK, NULL);

    /* Multi-part: the second header is walked too, and a lone NUL ends them. */
    start(&x, 0x1000u);
    attribute(&x, "a", "int", 4, 4);
    put(&x, "", 1);
    attribute(&x, "b\x80", "string", 1000000, 4);
    put(&x, "", 1);
    put(&x, "", 1);
    expect(dir, "multi-part: second header", &x, DR_ERR_PARSE,
           "attribute \"b\\x80\" declares 1000000 bytes");

    start(&x, 0x1000u);
    attribute(&x, "a", "int", 4, 4);
    put(&x, "", 1);
    attribute(&x, "b", "int", 4, 4);
    put(&x, "", 1);
    put(&x, "", 1);
    expect(dir, "multi-part: two good headers", &x, DR_OK, NULL);

    start(&x, 0);
    x.n = 6;
    expect(dir, "cut inside the version", &x, DR_ERR_PARSE, "inside its version field");

    tu_remove_dir(dir);
    return th_finish("test_exr_header_sizes");
}
