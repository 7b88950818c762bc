/* droplet_f32.c — the float32 droplet reader (dr_droplet_file.h): the count
 * comes from the size, then the records are read in blocks that stay in
 * cache and each is widened to double and checked in the same pass, straight
 * into the droplet array (no copy of the file is held). Errors name the
 * record index and byte offset. */
#include "droplet_file_internal.h"

#include "base_progress.h"
#include "dropref/dr_geometry_limits.h"

#include <errno.h>
#include <fcntl.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

enum { RECORD = 16, BLOCK_RECORDS = 16384 }; /* 256 KiB blocks */

static float le_float(const unsigned char *b)
{
    uint32_t u = (uint32_t)b[0] | (uint32_t)b[1] << 8 | (uint32_t)b[2] << 16 |
                 (uint32_t)b[3] << 24;
    float v;
    memcpy(&v, &u, sizeof v);
    return v;
}

/* Reads up to `want` bytes (fewer only at the end of the file). */
static ssize_t read_full(int fd, unsigned char *buf, size_t want)
{
    size_t got = 0;
    while (got < want) {
        ssize_t r = read(fd, buf + got, want - got);
        if (r < 0 && errno == EINTR)
            continue;
        if (r < 0)
            return -1;
        if (r == 0)
            break;
        got += (size_t)r;
    }
    return (ssize_t)got;
}

/* Widens and checks records [first, first + k) of the block into d. */
static dr_status convert_block(const char *path, const unsigned char *block, size_t first,
                               size_t k, dr_droplet *d, dr_error *err)
{
    for (size_t j = 0; j < k; j++) {
        const unsigned char *r = block + j * RECORD;
        dr_droplet *e = &d[first + j];
        e->center.x = (double)le_float(r);
        e->center.y = (double)le_float(r + 4);
        e->center.z = (double)le_float(r + 8);
        e->radius = (double)le_float(r + 12);
        dr_droplet_part part = DR_DROPLET_RADIUS;
        dr_error why;
        if (dr_droplet_check(e, &part, &why) != DR_OK)
            return dr_error_set(err, DR_ERR_INVALID,
                                "%s: record %zu (byte offset %zu), field %s: %s", path, first + j,
                                (first + j) * RECORD, droplet_field_names[part], why.message);
    }
    return DR_OK;
}

static dr_status read_records(int fd, const char *path, base_progress *pr, dr_droplet *d,
                              size_t n, dr_error *err)
{
    unsigned char *block = malloc((size_t)BLOCK_RECORDS * RECORD);
    if (!block)
        return dr_error_set(err, DR_ERR_NOMEM, "%s: out of memory for the read buffer", path);
    dr_status s = DR_OK;
    for (size_t first = 0; first < n && !s; first += BLOCK_RECORDS) {
        size_t want = n - first < BLOCK_RECORDS ? n - first : BLOCK_RECORDS;
        ssize_t got = read_full(fd, block, want * RECORD);
        if (got < 0)
            s = dr_error_set(err, DR_ERR_IO, "%s: read failed at record %zu: %s", path, first,
                             strerror(errno));
        else if ((size_t)got != want * RECORD)
            s = dr_error_set(err, DR_ERR_IO, "%s changed while being read (it ends at byte %zu)",
                             path, first * RECORD + (size_t)got);
        else
            s = convert_block(path, block, first, want, d, err);
        base_progress_update(pr, (double)(first + want) / (double)n);
    }
    /* A file that grew since its size was taken is not the file counted. */
    unsigned char extra;
    if (!s && read_full(fd, &extra, 1) != 0)
        s = dr_error_set(err, DR_ERR_IO, "%s changed while being read", path);
    free(block);
    return s;
}

dr_status droplet_f32_read(const char *path, const droplet_read_hooks *hooks, dr_droplet **out,
                           size_t *count, dr_error *err)
{
    *out = NULL;
    *count = 0;
    int fd = open(path, O_RDONLY | O_CLOEXEC);
    if (fd < 0)
        return dr_error_set(err, DR_ERR_IO, "cannot open \"%s\": %s", path, strerror(errno));
    base_progress pr;
    base_progress_begin(&pr, hooks->progress, hooks->progress_user, DR_PROGRESS_DROPLET_FILE,
                        "reading droplets %s", path);
    struct stat st;
    dr_status s = DR_OK;
    dr_droplet *d = NULL;
    size_t n = 0;
    if (fstat(fd, &st) != 0) {
        s = dr_error_set(err, DR_ERR_IO, "cannot stat \"%s\": %s", path, strerror(errno));
        goto done;
    }
    if (!S_ISREG(st.st_mode)) {
        s = dr_error_set(err, DR_ERR_IO, "\"%s\" is not a regular file", path);
        goto done;
    }
    size_t size = (size_t)st.st_size;
    if (size % RECORD != 0) {
        s = dr_error_set(err, DR_ERR_PARSE,
                         "%s: size %zu bytes is not a multiple of 16 (records of 4 little-endian "
                         "float32 x, y, z, r): truncated after record %zu",
                         path, size, size / RECORD);
        goto done;
    }
    n = size / RECORD;
    if ((s = hooks->alloc(hooks->user, n, &d, err)))
        goto done;
    s = read_records(fd, path, &pr, d, n, err);
done:
    base_progress_end(&pr, s == DR_OK);
    close(fd);
    if (s) {
        free(d);
        return s;
    }
    *out = d;
    *count = n;
    return DR_OK;
}
