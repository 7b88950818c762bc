/* dr_output_path.h — whether dropref may write a file at a path, decided
 * before any work is done.
 *
 * Every output is written to a temporary file and renamed over the path
 * (dr_atomic_file.h). rename(2) replaces whatever the name points to, so a
 * path that names a symbolic link, a device (as root, "-o /dev/null" would
 * replace /dev/null), a directory, or one of the run's own input files is
 * refused here, with a message naming the path and the option, before a
 * render spends minutes on an image that cannot be written.
 */
#ifndef DROPREF_DR_OUTPUT_PATH_H
#define DROPREF_DR_OUTPUT_PATH_H

#include <stddef.h>

#include "dropref/dr_error.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct dr_output_path_desc {
    const char *option;      /* how the user named it, for messages ("-o"); NULL: "output" */
    const char *extension;   /* required suffix, any case (".exr"); NULL: any */
    const char *const *inputs; /* files the run reads; the output must be none of them */
    size_t input_count;
} dr_output_path_desc;

/* DR_OK when path may be written: it ends in desc->extension; it does not
 * exist or is a regular file (not a symbolic link, directory, device, FIFO
 * or socket) that is none of desc->inputs (same device and inode, so hard
 * links and other spellings count); and its directory exists and lets
 * this process create files (asked with faccessat, nothing is created).
 * DR_ERR_INVALID for a path the
 * user must change, DR_ERR_IO when the directory is missing or not
 * writable; the message names the option and the path. */
dr_status dr_output_path_check(const char *path, const dr_output_path_desc *desc,
                               dr_error *err);

#ifdef __cplusplus
}
#endif
#endif
