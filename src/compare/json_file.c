/* json_file.c — JSON documents written to a temporary file and renamed, so
 * a reader never sees half a report. */
#include "json_file.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "dropref/dr_atomic_file.h"

/* Writes all of text, retrying short writes and EINTR; 0 or an errno. */
static int write_all(int fd, const char *text, size_t length)
{
    size_t done = 0;
    while (done < length) {
        ssize_t n = write(fd, text + done, length - done);
        if (n > 0)
            done += (size_t)n;
        else if (!(n < 0 && errno == EINTR))
            return n < 0 ? errno : EIO;
    }
    return 0;
}

dr_status compare_json_write_file(const json_t *root, const char *path, dr_error *err)
{
    char *text = json_dumps(root, JSON_INDENT(2) | JSON_REAL_PRECISION(17));
    if (!text)
        return dr_error_set(err, DR_ERR_NOMEM, "%s: out of memory formatting the JSON", path);
    dr_atomic_file f;
    dr_status st = dr_atomic_begin(path, &f, err);
    if (st != DR_OK) {
        free(text);
        return st;
    }
    int e = write_all(f.fd, text, strlen(text));
    if (!e)
        e = write_all(f.fd, "\n", 1);
    free(text);
    if (e) {
        dr_atomic_abort(&f);
        return dr_error_set(err, DR_ERR_IO, "%s: write failed: %s", path, strerror(e));
    }
    return dr_atomic_commit(&f, err);
}
