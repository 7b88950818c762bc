/* droplet_files.c — droplets from a CSV file (header "x,y,z,r") or from
 * little-endian float32 records (x y z r, 16 bytes each). Both are read in
 * two passes or by size, so the count is checked before anything is
 * allocated. CSV errors name FILE:LINE:COLUMN (1-based character column);
 * binary errors name the record index. Values are checked with the tracer's
 * own rule (dr_geometry_limits.h). */
#include "scene_internal.h"

#include "dropref/dr_geometry_limits.h"

#include <ctype.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

static const char *const field_names[4] = {"x", "y", "z", "r"};

static void strip_eol(char *line, ssize_t *len)
{
    while (*len > 0 && (line[*len - 1] == '\n' || line[*len - 1] == '\r'))
        line[--*len] = '\0';
}

static int is_blank(const char *line)
{
    for (; *line; line++)
        if (!isspace((unsigned char)*line))
            return 0;
    return 1;
}

static int header_ok(const char *line)
{
    /* "x,y,z,r", spaces around the names allowed. */
    const char *p = line;
    for (int k = 0; k < 4; k++) {
        while (*p == ' ' || *p == '\t')
            p++;
        if (*p != field_names[k][0])
            return 0;
        p++;
        while (*p == ' ' || *p == '\t')
            p++;
        if (k < 3 && *p++ != ',')
            return 0;
    }
    return *p == '\0';
}

/* Parses one data line into d (syntax only: four numbers); on error fills
 * msg and *column. field_column[k] receives the 1-based column of field k,
 * so the domain check can point at the offending number. */
static int parse_line(char *line, dr_droplet *d, size_t *column, size_t field_column[4],
                      char *msg, size_t msg_size)
{
    double t[4];
    char *p = line;
    for (int k = 0; k < 4; k++) {
        while (*p == ' ' || *p == '\t')
            p++;
        *column = (size_t)(p - line) + 1;
        field_column[k] = *column;
        if (*p == '\0') {
            snprintf(msg, msg_size, "expected 4 fields x,y,z,r, got %d", k);
            return 0;
        }
        char *end = NULL;
        t[k] = strtod(p, &end);
        char *after = end;
        while (*after == ' ' || *after == '\t')
            after++;
        if (end != p && k < 3 && *after == '\0') {
            *column = (size_t)(after - line) + 1;
            snprintf(msg, msg_size, "expected 4 fields x,y,z,r, got %d", k + 1);
            return 0;
        }
        if (end != p && k == 3 && *after == ',') {
            *column = (size_t)(after - line) + 1;
            snprintf(msg, msg_size, "more than 4 fields (expected x,y,z,r)");
            return 0;
        }
        if (end == p || *after != (k < 3 ? ',' : '\0')) {
            size_t cell_len = strcspn(p, ",");
            snprintf(msg, msg_size, "field %s: expected a number, got \"%.*s\"",
                     field_names[k], (int)(cell_len > 40 ? 40 : cell_len), p);
            return 0;
        }
        p = k < 3 ? after + 1 : after;
    }
    d->center.x = t[0];
    d->center.y = t[1];
    d->center.z = t[2];
    d->radius = t[3];
    return 1;
}

/* The tracer's rule (dr_geometry_limits.h) on a parsed line; on error fills
 * msg and points *column at the offending field. */
static int check_line(const dr_droplet *d, const size_t field_column[4], size_t *column,
                      char *msg, size_t msg_size)
{
    dr_droplet_part part = DR_DROPLET_RADIUS;
    dr_error why;
    if (dr_droplet_check(d, &part, &why) == DR_OK)
        return 1;
    *column = field_column[part];
    snprintf(msg, msg_size, "field %s: %.400s", field_names[part], why.message);
    return 0;
}

dr_status sc_droplets_csv(sc_ctx *ctx, const sc_path *path, const char *file,
                          dr_droplet **out, size_t *count)
{
    FILE *f = fopen(file, "rb");
    if (!f)
        return sc_fail(ctx, DR_ERR_IO, path, "cannot open \"%s\": %s", file, strerror(errno));
    char *line = NULL;
    size_t cap = 0;
    ssize_t len;
    dr_status s = DR_OK;
    dr_droplet *d = NULL;

    /* Pass 1: the header and the number of data lines. */
    size_t n = 0, line_no = 0;
    while ((len = getline(&line, &cap, f)) >= 0) {
        line_no++;
        strip_eol(line, &len);
        if (line_no == 1) {
            if (!header_ok(line)) {
                s = sc_fail(ctx, DR_ERR_PARSE, path, "%s:1:1: the header must be \"x,y,z,r\"",
                            file);
                goto done;
            }
        } else if (!is_blank(line)) {
            n++;
        }
    }
    if (line_no == 0) {
        s = sc_fail(ctx, DR_ERR_PARSE, path, "%s:1:1: empty file (expected header \"x,y,z,r\")",
                    file);
        goto done;
    }
    if ((s = sc_alloc_droplets(ctx, path, n, &d)))
        goto done;

    /* Pass 2: the values. */
    rewind(f);
    line_no = 0;
    size_t i = 0;
    while ((len = getline(&line, &cap, f)) >= 0) {
        line_no++;
        strip_eol(line, &len);
        if (line_no == 1 || is_blank(line))
            continue;
        if (i >= n) { /* the file grew between the passes */
            s = sc_fail(ctx, DR_ERR_IO, path, "%s changed while being read", file);
            goto done;
        }
        size_t column = 1, field_column[4];
        char msg[DR_ERROR_MESSAGE_SIZE / 2];
        /* Syntax is a parse error, a value outside the domain an invalid one. */
        dr_status bad = !parse_line(line, &d[i], &column, field_column, msg, sizeof msg)
                            ? DR_ERR_PARSE
                        : !check_line(&d[i], field_column, &column, msg, sizeof msg)
                            ? DR_ERR_INVALID
                            : DR_OK;
        if (bad) {
            s = sc_fail(ctx, bad, path, "%s:%zu:%zu: %s", file, line_no, column, msg);
            goto done;
        }
        i++;
    }
    if (i != n)
        s = sc_fail(ctx, DR_ERR_IO, path, "%s changed while being read", file);
done:
    free(line);
    fclose(f);
    if (s) {
        free(d);
        return s;
    }
    *out = d;
    *count = n;
    return DR_OK;
}

static float le_float(const unsigned char *b)
{
    uint32_t u = (uint32_t)b[0] | (uint32_t)b[1] << 8 | (uint32_t)b[2] << 16 |
                 (uint32_t)b[3] << 24;
    float v;
    memcpy(&v, &u, sizeof v);
    return v;
}

dr_status sc_droplets_f32(sc_ctx *ctx, const sc_path *path, const char *file,
                          dr_droplet **out, size_t *count)
{
    enum { RECORD = 16, CHUNK = 1024 };
    FILE *f = fopen(file, "rb");
    if (!f)
        return sc_fail(ctx, DR_ERR_IO, path, "cannot open \"%s\": %s", file, strerror(errno));
    struct stat st;
    dr_status s = DR_OK;
    dr_droplet *d = NULL;
    if (fstat(fileno(f), &st) != 0) {
        s = sc_fail(ctx, DR_ERR_IO, path, "cannot stat \"%s\": %s", file, strerror(errno));
        goto done;
    }
    size_t size = (size_t)st.st_size;
    if (size % RECORD != 0) {
        s = sc_fail(ctx, DR_ERR_PARSE, path,
                    "%s: size %zu bytes is not a multiple of 16 (records of 4 little-endian "
                    "float32 x, y, z, r): truncated after record %zu",
                    file, size, size / RECORD);
        goto done;
    }
    size_t n = size / RECORD;
    if ((s = sc_alloc_droplets(ctx, path, n, &d)))
        goto done;
    unsigned char buf[CHUNK * RECORD];
    for (size_t first = 0; first < n; first += CHUNK) {
        size_t want = n - first < CHUNK ? n - first : CHUNK;
        if (fread(buf, RECORD, want, f) != want) {
            s = sc_fail(ctx, DR_ERR_IO, path, "%s: read failed at record %zu", file, first);
            goto done;
        }
        for (size_t k = 0; k < want; k++) {
            dr_droplet *e = &d[first + k];
            const unsigned char *r = buf + k * RECORD;
            e->center.x = (double)le_float(r);
            e->center.y = (double)le_float(r + 4);
            e->center.z = (double)le_float(r + 8);
            e->radius = (double)le_float(r + 12);
            dr_droplet_part part = DR_DROPLET_RADIUS;
            dr_error why;
            if (dr_droplet_check(e, &part, &why) != DR_OK) {
                s = sc_fail(ctx, DR_ERR_INVALID, path,
                            "%s: record %zu (byte offset %zu), field %s: %s", file, first + k,
                            (first + k) * RECORD, field_names[part], why.message);
                goto done;
            }
        }
    }
    *out = d;
    *count = n;
done:
    fclose(f);
    if (s)
        free(d);
    return s;
}
