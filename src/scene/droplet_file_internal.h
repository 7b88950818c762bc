/* droplet_file_internal.h — what the droplet file reader and writer
 * (dr_droplet_file.h) share inside src/scene (not installed). */
#ifndef DROPREF_DROPLET_FILE_INTERNAL_H
#define DROPREF_DROPLET_FILE_INTERNAL_H

#include <stddef.h>

#include "dropref/dr_droplet_file.h"

/* The fields of a record, in file order, as messages name them. */
extern const char *const droplet_field_names[4];

/* How a reader gets its memory and reports its progress: the public reader
 * holds the count to a maximum, the scene loader to its limits and memory
 * budget (droplet_alloc.c). */
typedef struct droplet_read_hooks {
    /* Called once, when the count is known and before any droplet is
     * parsed: allocates n droplets (n may be 0: *out may stay NULL) or fails
     * with a message of its own. */
    dr_status (*alloc)(void *user, size_t n, dr_droplet **out, dr_error *err);
    void *user;
    dr_progress_fn progress; /* may be NULL */
    void *progress_user;
} droplet_read_hooks;

/* The readers of the two formats; messages as dr_droplet_file.h says. On
 * failure *out is NULL (whatever alloc gave is freed). */
dr_status droplet_csv_read(const char *path, const droplet_read_hooks *hooks, dr_droplet **out,
                           size_t *count, dr_error *err);
dr_status droplet_f32_read(const char *path, const droplet_read_hooks *hooks, dr_droplet **out,
                           size_t *count, dr_error *err);

#endif
