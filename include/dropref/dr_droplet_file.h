/* dr_droplet_file.h — droplet files, read and written: the two formats a
 * scene's {"file": ...} droplet source names (docs/scene.md "Droplets").
 *
 * CSV: a header line "x,y,z,r" (spaces or tabs around the names allowed),
 *   then one droplet per line: four comma-separated numbers in strtod's
 *   syntax, spaces or tabs around each. Blank lines are skipped; "\r\n"
 *   endings are accepted. Errors read "FILE:LINE:COLUMN: ..." (1-based
 *   byte column), e.g. "drops.csv:3:3: field y: expected a number, got
 *   \"abc\"" (DR_ERR_PARSE) or "drops.csv:2:7: field r: radius 0 is not a
 *   finite positive number" (DR_ERR_INVALID: the rule of
 *   dr_geometry_limits.h).
 * F32: records of four little-endian IEEE float32 x, y, z, r (16 bytes
 *   each, no header); the size must be a multiple of 16 (else
 *   DR_ERR_PARSE). A bad value names its record (0-based), byte offset and
 *   field: "drops.f32: record 2 (byte offset 32), field r: radius -1 is not
 *   a finite positive number".
 *
 * Every droplet read is held to dr_droplet_check, so what reads is what the
 * tracer takes. The reader counts before it allocates (the CSV in a first
 * pass over the file), so a limit is enforced before any memory is taken.
 */
#ifndef DROPREF_DR_DROPLET_FILE_H
#define DROPREF_DR_DROPLET_FILE_H

#include <stddef.h>

#include "dropref/dr_error.h"
#include "dropref/dr_progress.h"
#include "dropref/dr_types.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum dr_droplet_format {
    DR_DROPLET_FORMAT_CSV = 0,
    DR_DROPLET_FORMAT_F32 = 1
} dr_droplet_format;

/* "csv" or "f32"; NULL for any other value. */
const char *dr_droplet_format_name(dr_droplet_format format);

typedef struct dr_droplet_read_desc {
    /* More droplets than this: DR_ERR_NOMEM naming both numbers, before
     * anything is allocated. 0: no limit but memory. */
    size_t max_droplets;
    /* DR_PROGRESS_DROPLET_FILE steps (dr_progress.h); may be NULL. */
    dr_progress_fn progress;
    void *progress_user;
} dr_droplet_read_desc;

/* Reads a droplet file. On success *out is a malloc'ed array of *count
 * droplets (free it with free()); a file without droplets gives *count 0
 * and *out NULL. desc may be NULL. On failure *out is NULL and the message
 * names the file and the place (see above). */
dr_status dr_droplets_read(const char *path, dr_droplet_format format,
                           const dr_droplet_read_desc *desc, dr_droplet **out, size_t *count,
                           dr_error *err);

/* Writes `count` droplets (0 is allowed: a CSV of the header alone, an
 * empty f32 file) to `path` through a temporary file renamed over it
 * (dr_atomic_file.h), so `path` holds the old file or the whole new one.
 *
 * CSV: each double as the shortest decimal that strtod reads back to the
 *   same double ("%.15g", "%.16g" or "%.17g", the first that does), so
 *   dr_droplets_read gives back the very same doubles.
 * F32: each double rounded to the nearest float32; dr_droplets_read gives
 *   back exactly those floats.
 *
 * Every droplet, as it will read back (for F32: rounded to float32), must
 * pass dr_droplet_check: otherwise DR_ERR_INVALID naming the path, the
 * droplet index and the field ("... does not fit float32: write CSV" when
 * the rounding is what breaks it), and `path` is left as it was. */
dr_status dr_droplets_write(const char *path, dr_droplet_format format,
                            const dr_droplet *droplets, size_t count, dr_error *err);

#ifdef __cplusplus
}
#endif
#endif
