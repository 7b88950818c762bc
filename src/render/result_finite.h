/* result_finite.h — the oracle never writes a non-finite value silently. */
#ifndef DROPREF_RENDER_RESULT_FINITE_H
#define DROPREF_RENDER_RESULT_FINITE_H

#include "dropref/dr_error.h"
#include "dropref/dr_render.h"

/* DR_OK when every value of every channel is finite; otherwise
 * DR_ERR_INVALID naming the scene, the channel and the first pixel (row
 * 0 at the top). The scene's domain (docs/scene.md) is chosen so that this
 * never fires; it is the last line, should a case slip past it. */
dr_status result_check_finite(const dr_render_result *r, const char *scene_name,
                              dr_error *err);

#endif
