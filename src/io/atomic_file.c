/* atomic_file.c — temporary file + rename, so outputs appear complete or not
 * at all (see dr_atomic_file.h). */
#include "dropref/dr_atomic_file.h"

#include <errno.h>
#include <fcntl.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

enum { SUFFIX_LETTERS = 6, MAX_ATTEMPTS = 64 };

/* splitmix64 finaliser: spreads pid, time and attempt over the suffix. */
static uint64_t mix64(uint64_t x)
{
    x += 0x9E3779B97F4A7C15ull;
    x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
    x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
    return x ^ (x >> 31);
}

/* Writes "<path>.tmp-XXXXXX" into temp (which has room for it). The letters
 * need not be unpredictable, only unlikely to collide: O_EXCL makes a
 * collision a retry, not a clobber. mkstemp() is not used because it creates
 * the file with mode 0600 instead of honouring the umask. */
static void make_temp_name(char *temp, const char *path, const void *salt,
                           int attempt)
{
    static const char letters[] =
        "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789";
    struct timespec now = {0, 0};
    clock_gettime(CLOCK_REALTIME, &now);
    uint64_t h = mix64((uint64_t)getpid() ^ mix64((uint64_t)now.tv_nsec) ^
                       mix64((uint64_t)now.tv_sec) ^
                       mix64((uint64_t)(uintptr_t)salt) ^
                       mix64((uint64_t)attempt));
    size_t n = strlen(path);
    memcpy(temp, path, n);
    memcpy(temp + n, ".tmp-", 5);
    for (int i = 0; i < SUFFIX_LETTERS; i++) {
        temp[n + 5 + (size_t)i] = letters[h % (sizeof letters - 1)];
        h /= (sizeof letters - 1);
    }
    temp[n + 5 + SUFFIX_LETTERS] = '\0';
}

static void release(dr_atomic_file *f)
{
    free(f->path);
    free(f->temp_path);
    f->path = NULL;
    f->temp_path = NULL;
    f->fd = -1;
}

dr_status dr_atomic_begin(const char *path, dr_atomic_file *f, dr_error *err)
{
    if (!f)
        return dr_error_set(err, DR_ERR_INVALID, "dr_atomic_begin: f is NULL");
    f->fd = -1;
    f->path = NULL;
    f->temp_path = NULL;
    if (!path || !path[0])
        return dr_error_set(err, DR_ERR_INVALID,
                            "dr_atomic_begin: the output path is empty");
    size_t n = strlen(path);
    f->path = malloc(n + 1);
    f->temp_path = malloc(n + 5 + SUFFIX_LETTERS + 1);
    if (!f->path || !f->temp_path) {
        release(f);
        return dr_error_set(err, DR_ERR_NOMEM,
                            "%s: out of memory for the temporary name", path);
    }
    memcpy(f->path, path, n + 1);
    for (int attempt = 0; attempt < MAX_ATTEMPTS; attempt++) {
        make_temp_name(f->temp_path, path, f, attempt);
        int fd = open(f->temp_path, O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC,
                      0666);
        if (fd >= 0) {
            f->fd = fd;
            return DR_OK;
        }
        if (errno != EEXIST) {
            int e = errno;
            dr_error_set(err, DR_ERR_IO,
                         "%s: cannot create the temporary file %s: %s", path,
                         f->temp_path, strerror(e));
            release(f);
            return DR_ERR_IO;
        }
    }
    dr_error_set(err, DR_ERR_IO,
                 "%s: cannot create a temporary file next to it "
                 "(%d names taken)", path, MAX_ATTEMPTS);
    release(f);
    return DR_ERR_IO;
}

dr_status dr_atomic_write_all(dr_atomic_file *f, const void *bytes, size_t size,
                              dr_error *err)
{
    if (!f || f->fd < 0 || !f->temp_path)
        return dr_error_set(err, DR_ERR_INVALID,
                            "dr_atomic_write_all: no temporary file is open");
    const char *p = bytes;
    size_t done = 0;
    while (done < size) {
        ssize_t n = write(f->fd, p + done, size - done);
        if (n < 0 && errno == EINTR)
            continue;
        if (n <= 0) {
            int e = n < 0 ? errno : ENOSPC; /* write() of 0 bytes: no room */
            return dr_error_set(err, DR_ERR_IO,
                                "%s: writing the temporary file %s failed after %zu of %zu "
                                "bytes: %s",
                                f->path, f->temp_path, done, size, strerror(e));
        }
        done += (size_t)n;
    }
    return DR_OK;
}

dr_status dr_atomic_commit(dr_atomic_file *f, dr_error *err)
{
    if (!f || f->fd < 0 || !f->path || !f->temp_path)
        return dr_error_set(err, DR_ERR_INVALID,
                            "dr_atomic_commit: no temporary file is open");
    /* fsync before rename: otherwise a crash can leave the new name pointing
     * at an empty file on some file systems. */
    const char *step = NULL;
    int e = 0;
    if (fsync(f->fd) != 0) {
        step = "flushing";
        e = errno;
    }
    if (close(f->fd) != 0 && !step) {
        step = "closing";
        e = errno;
    }
    f->fd = -1;
    if (!step && rename(f->temp_path, f->path) != 0) {
        step = "renaming";
        e = errno;
    }
    if (step) {
        dr_error_set(err, DR_ERR_IO, "%s: %s the temporary file %s failed: %s",
                     f->path, step, f->temp_path, strerror(e));
        unlink(f->temp_path);
        release(f);
        return DR_ERR_IO;
    }
    release(f);
    return DR_OK;
}

void dr_atomic_abort(dr_atomic_file *f)
{
    if (!f)
        return;
    /* temp_path, not fd, says whether begin succeeded: a zeroed struct has
     * fd 0, which must not be closed. */
    if (!f->temp_path)
        return;
    if (f->fd >= 0)
        close(f->fd);
    unlink(f->temp_path);
    release(f);
}
