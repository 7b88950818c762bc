/* render_rows.h — the rows of an image rendered on worker threads.
 *
 * Rows are handed out by an atomic counter, and a row's pixels depend only
 * on the scene and their coordinates, so any number of threads gives the
 * same bits. The calling thread reports progress (about ten times a second)
 * while the workers run; with a tile source it serves the source instead.
 */
#ifndef DROPREF_RENDER_ROWS_H
#define DROPREF_RENDER_ROWS_H

#include <stdint.h>

#include "dropref/dr_error.h"
#include "render_plan.h"

/* Renders one row j of the image; `user` is render_rows_run's. */
typedef void (*render_row_fn)(void *user, uint32_t j);

/* Told the fraction of rows done, from the calling thread. */
typedef void (*render_rows_progress)(void *ctx, double fraction);

/* Runs row(user, j) for every j in [0, height) on plan->threads threads,
 * calling progress (when not NULL) about ten times a second and once with
 * 1 at the end; with a tile source (plan->tiles, dr_tile_source) only for
 * the rows of the tiles it hands out (render_tiles.c), and no progress (the
 * source knows the whole). Fails when no thread can be started, or with the
 * source's failure or a tile outside the image. */
dr_status render_rows_run(const render_plan *plan, uint32_t height, render_row_fn row,
                          void *user, render_rows_progress progress, void *progress_ctx,
                          dr_error *err);

#endif
