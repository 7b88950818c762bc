/* dr_atomic_file.h — write a file under a temporary name, rename on success.
 *
 * A reader of `path` sees either the old file or the complete new one, never
 * a half-written file: dr_atomic_begin() creates "<path>.tmp-XXXXXX" in the
 * same directory (so the final rename(2) stays on one file system and is
 * atomic), the caller writes through `fd` or reopens `temp_path` by name,
 * and dr_atomic_commit() flushes it to disk and renames it over `path`.
 * dr_atomic_abort() removes the temporary file and leaves `path` untouched.
 *
 *     dr_atomic_file f;
 *     if (dr_atomic_begin("out.exr", &f, err) != DR_OK) return err->status;
 *     if (write_everything(f.fd) != DR_OK) { dr_atomic_abort(&f); ... }
 *     return dr_atomic_commit(&f, err);  // on failure the temp is removed too
 *
 * Exactly one of commit or abort must follow a successful begin; both release
 * everything begin acquired. The file is created with mode 0666 filtered by
 * the process umask, like fopen(path, "w") would.
 */
#ifndef DROPREF_DR_ATOMIC_FILE_H
#define DROPREF_DR_ATOMIC_FILE_H

#include <stddef.h>

#include "dropref/dr_error.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct dr_atomic_file {
    int fd;          /* open for writing (O_WRONLY), positioned at 0 */
    char *path;      /* the final path (a copy) */
    char *temp_path; /* the temporary file, same directory as path */
} dr_atomic_file;

/* Creates the temporary file. Fails (DR_ERR_IO, naming path and the system's
 * reason) when the directory does not exist or is not writable. On failure
 * *f holds nothing that needs releasing. */
dr_status dr_atomic_begin(const char *path, dr_atomic_file *f, dr_error *err);

/* Writes all `size` bytes through f->fd, checking every write: a full disk
 * (ENOSPC), a file size limit or an I/O error is DR_ERR_IO naming path and
 * the system's reason, never a silently short file. The caller then aborts
 * or commits as usual. */
dr_status dr_atomic_write_all(dr_atomic_file *f, const void *bytes, size_t size,
                              dr_error *err);

/* fsync + close + rename(temp_path, path). On any failure the temporary file
 * is removed, the old `path` (if any) is left as it was, and the error names
 * both. Releases *f in every case. */
dr_status dr_atomic_commit(dr_atomic_file *f, dr_error *err);

/* Closes and removes the temporary file; `path` is left as it was. Safe to
 * call on a zeroed dr_atomic_file. */
void dr_atomic_abort(dr_atomic_file *f);

#ifdef __cplusplus
}
#endif
#endif
