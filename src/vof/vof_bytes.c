/* vof_bytes.c — the readers' one way from a file (or bytes in memory) to a
 * bounded buffer: size checked against the budget before anything is
 * allocated, gzip inflated where the format allows it (OpenFOAM's .gz
 * files), a NUL after the last byte for the text scanners. */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "vof_internal.h"

static int is_gzip(const unsigned char *p, size_t n)
{
    return n >= 2 && p[0] == 0x1f && p[1] == 0x8b;
}

dr_status vof_bytes_copy(vof_budget *b, const char *name, const void *data, size_t size,
                         vof_gzip gzip, vof_bytes *out)
{
    out->data = NULL;
    out->size = 0;
    const unsigned char *in = data;
    /* The budget's messages name this file while it is read. */
    const char *outer = b->name;
    b->name = name;
    dr_status s = DR_OK;
    if (gzip == VOF_GUNZIP && is_gzip(in, size)) {
        s = vof_gunzip(b, in, size, &out->data, &out->size);
    } else if (!(out->data = vof_alloc(b, size + 1, 1, "bytes of file"))) {
        s = DR_ERR_NOMEM;
    } else {
        if (size)
            memcpy(out->data, in, size);
        out->data[size] = '\0';
        out->size = size;
    }
    b->name = outer;
    return s;
}

dr_status vof_bytes_read(vof_budget *b, const char *path, vof_gzip gzip, vof_bytes *out)
{
    out->data = NULL;
    out->size = 0;
    FILE *fp = fopen(path, "rb");
    if (!fp)
        return dr_error_set(b->err, DR_ERR_IO, "cannot open \"%s\": %s", path, strerror(errno));
    struct stat st;
    if (fstat(fileno(fp), &st) != 0 || !S_ISREG(st.st_mode)) {
        fclose(fp);
        return dr_error_set(b->err, DR_ERR_IO, "\"%s\" is not a readable file", path);
    }
    size_t n = (size_t)st.st_size;
    const char *outer = b->name;
    b->name = path;
    unsigned char *buf = vof_alloc(b, n + 1, 1, "bytes of file");
    b->name = outer;
    if (!buf) {
        fclose(fp);
        return DR_ERR_NOMEM;
    }
    if (n && fread(buf, 1, n, fp) != n) {
        fclose(fp);
        vof_release(b, n + 1, 1);
        free(buf);
        return dr_error_set(b->err, DR_ERR_IO, "%s: read failed", path);
    }
    fclose(fp);
    buf[n] = '\0';
    if (gzip == VOF_GUNZIP && is_gzip(buf, n)) {
        dr_status s = vof_bytes_copy(b, path, buf, n, gzip, out);
        vof_release(b, n + 1, 1);
        free(buf);
        return s;
    }
    out->data = buf;
    out->size = n;
    return DR_OK;
}

void vof_bytes_free(vof_budget *b, vof_bytes *bytes)
{
    if (bytes->data) {
        vof_release(b, bytes->size + 1, 1);
        free(bytes->data);
    }
    bytes->data = NULL;
    bytes->size = 0;
}
