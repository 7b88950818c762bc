/* droplet_csv.c — the CSV droplet reader (dr_droplet_file.h).
 *
 * Two passes over the file: the first checks the header and counts the
 * data lines, so the count is held to the limits before anything is
 * allocated; the second parses them. Both stream the file through one
 * buffer (1 MiB, grown only to hold a longer line) and NUL-terminate each
 * line in place, so no line is copied or allocated. Errors name
 * FILE:LINE:COLUMN (1-based byte column). */
#include "droplet_file_internal.h"

#include "base_progress.h"
#include "decimal_parse.h"
#include "dropref/dr_geometry_limits.h"

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

enum { CSV_BUFFER_BYTES = 1 << 20 };

/* The counting pass is a memchr over the file, a small part of the parse:
 * its share of the step's progress. */
static const double COUNT_SHARE = 0.1;

typedef struct line_reader {
    int fd;
    char *buf;           /* cap bytes of data + 1 for a NUL after the last line */
    size_t cap;
    size_t start, end;   /* the bytes not handed out yet: buf[start, end) */
    size_t scanned;      /* buf[start, scanned) holds no '\n' */
    int eof;
    unsigned long long consumed; /* bytes of the file handed out as lines */
} line_reader;

enum { LINE_END = 0, LINE_OK = 1, LINE_READ_FAILED = -1, LINE_NO_MEMORY = -2 };

static void reader_rewind(line_reader *r)
{
    r->start = r->end = r->scanned = 0;
    r->eof = 0;
    r->consumed = 0;
}

/* The next line without its '\n', NUL-terminated in place in the buffer. */
static int next_line(line_reader *r, char **line, size_t *len)
{
    for (;;) {
        char *nl = memchr(r->buf + r->scanned, '\n', r->end - r->scanned);
        if (nl || (r->eof && r->start < r->end)) {
            char *stop = nl ? nl : r->buf + r->end;
            *stop = '\0';
            *line = r->buf + r->start;
            *len = (size_t)(stop - *line);
            r->consumed += *len + (nl != NULL);
            r->start = r->scanned = (size_t)(stop - r->buf) + (nl != NULL);
            if (!nl)
                r->start = r->scanned = r->end;
            return LINE_OK;
        }
        r->scanned = r->end;
        if (r->eof)
            return LINE_END;
        if (r->start > 0) { /* the partial line to the front */
            memmove(r->buf, r->buf + r->start, r->end - r->start);
            r->end -= r->start;
            r->scanned -= r->start;
            r->start = 0;
        }
        if (r->end == r->cap) { /* a line longer than the buffer */
            char *grown = r->cap <= ((size_t)-1) / 4 ? realloc(r->buf, 2 * r->cap + 1) : NULL;
            if (!grown)
                return LINE_NO_MEMORY;
            r->buf = grown;
            r->cap *= 2;
        }
        ssize_t got = read(r->fd, r->buf + r->end, r->cap - r->end);
        if (got < 0 && errno == EINTR)
            continue;
        if (got < 0)
            return LINE_READ_FAILED;
        if (got == 0)
            r->eof = 1;
        r->end += (size_t)got;
    }
}

/* Line endings "\r\n" (and any run of '\r' before the '\n'). */
static void strip_cr(const char *line, size_t *len)
{
    while (*len > 0 && line[*len - 1] == '\r')
        --*len;
}

static int is_space(char c)
{
    return c == ' ' || c == '\t' || c == '\v' || c == '\f' || c == '\r';
}

static int is_blank(const char *line, size_t len)
{
    for (size_t i = 0; i < len; i++)
        if (!is_space(line[i]))
            return 0;
    return 1;
}

static int header_ok(const char *line, size_t len)
{
    /* "x,y,z,r", spaces around the names allowed. */
    const char *p = line, *end = line + len;
    for (int k = 0; k < 4; k++) {
        while (p < end && (*p == ' ' || *p == '\t'))
            p++;
        if (p == end || *p != droplet_field_names[k][0])
            return 0;
        p++;
        while (p < end && (*p == ' ' || *p == '\t'))
            p++;
        if (k < 3 && (p == end || *p++ != ','))
            return 0;
    }
    return p == end;
}

/* Parses one data line (NUL-terminated, no NUL inside) into d: syntax only,
 * four numbers; on error fills msg and *column. field_column[k] receives the
 * 1-based column of field k, so the domain check can point at the
 * offending number. */
static int parse_line(char *line, int fast, dr_droplet *d, size_t *column,
                      size_t field_column[4], char *msg, size_t msg_size)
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
        t[k] = decimal_parse(p, &end, fast);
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
                     droplet_field_names[k], (int)(cell_len > 40 ? 40 : cell_len), p);
            return 0;
        }
        p = k < 3 ? after + 1 : after;
    }
    d->center.x = t[0];
    d->center.y = t[1];
    d->center.z = t[2];
    d->radius = t[3];
    *column = (size_t)(p - line) + 1; /* where the parse stopped: the line's NUL */
    return 1;
}

/* One data line: DR_OK, DR_ERR_PARSE (syntax) or DR_ERR_INVALID (the
 * droplet rule, dr_geometry_limits.h), with msg and *column set. The rule
 * formats nothing for a droplet that passes. */
static dr_status read_line(char *line, size_t len, int fast, dr_droplet *d, size_t *column,
                           char *msg, size_t msg_size)
{
    size_t field_column[4];
    /* The parse stops at the first NUL: one before the line's end is a
     * byte the text cannot hold, whatever the parse made of the rest. */
    if (!parse_line(line, fast, d, column, field_column, msg, msg_size) || *column != len + 1) {
        size_t text = strlen(line);
        if (text == len)
            return DR_ERR_PARSE;
        *column = text + 1;
        snprintf(msg, msg_size, "a NUL byte (expected text)");
        return DR_ERR_PARSE;
    }
    dr_droplet_part part = DR_DROPLET_RADIUS;
    dr_error why;
    if (dr_droplet_check(d, &part, &why) == DR_OK)
        return DR_OK;
    *column = field_column[part];
    snprintf(msg, msg_size, "field %s: %.400s", droplet_field_names[part], why.message);
    return DR_ERR_INVALID;
}

static dr_status line_failure(int rc, const char *path, size_t line_no, dr_error *err)
{
    if (rc == LINE_NO_MEMORY)
        return dr_error_set(err, DR_ERR_NOMEM, "%s:%zu: out of memory for a line this long",
                            path, line_no);
    return dr_error_set(err, DR_ERR_IO, "%s: read failed: %s", path, strerror(errno));
}

/* Pass 1: the header and the number of data lines. */
static dr_status count_lines(line_reader *r, const char *path, base_progress *pr,
                             double size, size_t *n, dr_error *err)
{
    size_t line_no = 0, data = 0;
    char *line;
    size_t len;
    int rc;
    while ((rc = next_line(r, &line, &len)) == LINE_OK) {
        line_no++;
        strip_cr(line, &len);
        if (line_no == 1) {
            if (!header_ok(line, len))
                return dr_error_set(err, DR_ERR_PARSE, "%s:1:1: the header must be \"x,y,z,r\"",
                                    path);
        } else if (!is_blank(line, len)) {
            data++;
        }
        if ((line_no & 4095) == 0)
            base_progress_update(pr, COUNT_SHARE * (double)r->consumed / size);
    }
    if (rc != LINE_END)
        return line_failure(rc, path, line_no + 1, err);
    if (line_no == 0)
        return dr_error_set(err, DR_ERR_PARSE, "%s:1:1: empty file (expected header \"x,y,z,r\")",
                            path);
    *n = data;
    return DR_OK;
}

/* Pass 2: the values of the n data lines counted. */
static dr_status parse_lines(line_reader *r, const char *path, base_progress *pr, double size,
                             dr_droplet *d, size_t n, dr_error *err)
{
    size_t line_no = 0, i = 0;
    int fast = decimal_fast_available();
    char *line;
    size_t len;
    int rc;
    while ((rc = next_line(r, &line, &len)) == LINE_OK) {
        line_no++;
        strip_cr(line, &len);
        line[len] = '\0';
        if (line_no == 1 || is_blank(line, len))
            continue;
        if (i >= n) /* the file grew between the passes */
            return dr_error_set(err, DR_ERR_IO, "%s changed while being read", path);
        size_t column = 1;
        char msg[DR_ERROR_MESSAGE_SIZE / 2];
        dr_status bad = read_line(line, len, fast, &d[i], &column, msg, sizeof msg);
        if (bad)
            return dr_error_set(err, bad, "%s:%zu:%zu: %s", path, line_no, column, msg);
        if ((++i & 4095) == 0)
            base_progress_update(pr, COUNT_SHARE + (1.0 - COUNT_SHARE) * (double)r->consumed / size);
    }
    if (rc != LINE_END)
        return line_failure(rc, path, line_no + 1, err);
    if (i != n)
        return dr_error_set(err, DR_ERR_IO, "%s changed while being read", path);
    return DR_OK;
}

dr_status droplet_csv_read(const char *path, const droplet_read_hooks *hooks, dr_droplet **out,
                           size_t *count, dr_error *err)
{
    *out = NULL;
    *count = 0;
    line_reader r;
    memset(&r, 0, sizeof r);
    r.fd = open(path, O_RDONLY | O_CLOEXEC);
    if (r.fd < 0)
        return dr_error_set(err, DR_ERR_IO, "cannot open \"%s\": %s", path, strerror(errno));
    struct stat st;
    dr_status s = DR_OK;
    dr_droplet *d = NULL;
    size_t n = 0;
    base_progress pr;
    base_progress_begin(&pr, hooks->progress, hooks->progress_user, DR_PROGRESS_DROPLET_FILE,
                        "reading droplets %s", path);
    if (fstat(r.fd, &st) != 0) {
        s = dr_error_set(err, DR_ERR_IO, "cannot stat \"%s\": %s", path, strerror(errno));
        goto done;
    }
    /* Read twice: a pipe or a device would not give the same bytes again. */
    if (!S_ISREG(st.st_mode)) {
        s = dr_error_set(err, DR_ERR_IO, "\"%s\" is not a regular file", path);
        goto done;
    }
    double size = st.st_size > 0 ? (double)st.st_size : 1.0;
    r.cap = CSV_BUFFER_BYTES;
    if (!(r.buf = malloc(r.cap + 1))) {
        s = dr_error_set(err, DR_ERR_NOMEM, "%s: out of memory for the read buffer", path);
        goto done;
    }
    if ((s = count_lines(&r, path, &pr, size, &n, err)) ||
        (s = hooks->alloc(hooks->user, n, &d, err)))
        goto done;
    if (lseek(r.fd, 0, SEEK_SET) != 0) {
        s = dr_error_set(err, DR_ERR_IO, "%s: cannot read it again: %s", path, strerror(errno));
        goto done;
    }
    reader_rewind(&r);
    s = parse_lines(&r, path, &pr, size, d, n, err);
done:
    base_progress_end(&pr, s == DR_OK);
    free(r.buf);
    close(r.fd);
    if (s) {
        free(d);
        return s;
    }
    *out = d;
    *count = n;
    return DR_OK;
}
