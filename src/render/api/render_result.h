/* render_result.h — building a dr_render_result from a render plan.
 *
 * Every backend's image has the channels of docs/model.md §9, §11 in one
 * order (beauty R G B A; variance.R/G/B when spp > 1; <term>.R/G/B for each
 * row of DR_TERM_TABLE when the plan has term layers; depth.Z;
 * normal.X/Y/Z; id.id; layers.count) and the same metadata (effects, scene
 * hash, spp, seed, version, backend, silhouette, hemisphere pole, layers,
 * scene), both decided here from the plan; a backend may add layers
 * (render_result_add_layer) and attributes of its own after those.
 */
#ifndef DROPREF_RENDER_RESULT_H
#define DROPREF_RENDER_RESULT_H

#include "dropref/dr_render.h"
#include "render_plan.h"

/* Where each channel's floats are (width·height each, row 0 at the top). */
typedef struct result_planes {
    float *beauty[4];   /* R G B A */
    float *variance[3]; /* NULL when spp = 1 */
    float *term[DR_TERM_COUNT][3]; /* NULL without term layers */
    float *depth, *normal[3], *id, *layer_count;
} result_planes;

/* A zeroed result with every channel and the common metadata of the plan.
 * Fails with DR_ERR_NOMEM naming the scene and the image size. */
dr_status render_result_create(const render_plan *plan, dr_render_result **out,
                               result_planes *planes, dr_error *err);

/* Adds a string attribute (copied) after the common ones. */
dr_status render_result_add_attr(dr_render_result *result, const char *name, const char *value,
                                 dr_error *err);

/* Sets an attribute, replacing the value of one already there (e.g. the
 * spp a target-noise render ended with). */
dr_status render_result_set_attr(dr_render_result *result, const char *name, const char *value,
                                 dr_error *err);

/* Adds a backend's own layer after the common channels: `channels` zeroed
 * channels "<layer>.<suffix>", their floats returned in planes[0 …]. */
dr_status render_result_add_layer(dr_render_result *result, const char *layer, int channels,
                                  const char *const *suffixes, float **planes, dr_error *err);

/* What the render cost; image_bytes is filled in by the result itself. */
void render_result_set_stats(dr_render_result *result, const dr_render_stats *stats);

/* Stores pixel p from its sums over spp samples (docs/model.md §11): the
 * mean of every term, the beauty mean, the variance of that mean (spp > 1,
 * the sample variance over spp) and the covered fraction A. */
/* Stores the beauty mean, its variance (spp > 1) and A of pixel p from the
 * sums over spp samples: the part of result_finish_pixel every backend
 * has. */
void result_finish_beauty(const result_planes *pl, size_t p, uint32_t spp, dr_rgb beauty_sum,
                          dr_rgb beauty_sq, uint32_t covered);

void result_finish_pixel(const result_planes *pl, size_t p, uint32_t spp,
                         const dr_rgb term_sum[DR_TERM_COUNT], dr_rgb beauty_sum,
                         dr_rgb beauty_sq, uint32_t covered);

#endif
