/* render_tiles.h — the rows of the tiles a dr_tile_source hands out
 * (dr_render.h), on the plan's worker threads; render_rows_run's path when
 * the plan has a source. */
#ifndef DROPREF_RENDER_TILES_H
#define DROPREF_RENDER_TILES_H

#include "render_rows.h"

dr_status render_tiles_run(const render_plan *plan, uint32_t height, render_row_fn row,
                           void *user, dr_error *err);

#endif
