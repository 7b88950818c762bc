/* image_budget.h — a render's image memory, held to the scene's memory
 * budget before anything is allocated (both backends call it). */
#ifndef DROPREF_RENDER_IMAGE_BUDGET_H
#define DROPREF_RENDER_IMAGE_BUDGET_H

#include <stddef.h>

#include "dropref/dr_error.h"
#include "dropref/dr_scene.h"

/* What the droplets and meshes left of the scene's memory budget (at
 * least 1, so that it never reads as "no bound"). */
size_t render_memory_left(const dr_scene_data *s);

/* DR_OK when float_planes planes of width x height floats fit in what the
 * droplets and meshes left of dr_scene_load_desc.max_memory_bytes
 * (s->max_memory_bytes - s->memory_bytes); otherwise DR_ERR_NOMEM with the
 * numbers: planes, pixels, bytes needed, bytes left and the limit's name.
 * `backend` names the renderer in the message ("model", "GL"). */
dr_status render_image_budget(const dr_scene_data *s, size_t float_planes, const char *backend,
                              dr_error *err);

#endif
