/* render_result.h — building a dr_render_result from a render plan.
 *
 * Every backend's image has the channels of docs/model.md §9, §11 in one
 * order (beauty R G B A; variance.R/G/B when spp > 1; <term>.R/G/B for each
 * row of DR_TERM_TABLE when the plan has term layers; depth.Z;
 * normal.X/Y/Z; id.id; layers.count) and the same metadata (effects, scene
 * hash, spp, seed, version, backend, silhouette, hemisphere pole, layers,
 * scene; frame for a frame of a time series, docs/scene.md "Frames"), both
 * decided here from the plan; a backend may add layers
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
 * Before anything is allocated, the result's planes and `host_planes` more
 * (float planes of the image's size the backend itself holds during the
 * render) are held to the scene's memory budget
 * (dr_scene_load_desc.max_memory_bytes, less what the droplets and meshes
 * took). Fails with DR_ERR_NOMEM naming the scene and the numbers. */
dr_status render_result_create(const render_plan *plan, size_t host_planes,
                               dr_render_result **out, result_planes *planes, dr_error *err);

/* Adds a string attribute (copied) after the common ones. */
dr_status render_result_add_attr(dr_render_result *result, const char *name, const char *value,
                                 dr_error *err);

/* Channel `index`'s floats, writable (NULL when out of range): for the
 * layers that put a result together from tiles rendered elsewhere (the MPI
 * gather, src/mpi/). */
float *render_result_channel_data(dr_render_result *result, size_t index);

/* The number of float channels render_result_create gives the plan. */
size_t render_result_plane_count(const render_plan *plan);

/* DR_OK when every value of every channel is finite; otherwise
 * DR_ERR_NONFINITE naming the scene, the channel and the first pixel (row 0
 * at the top). The scene's domain (docs/scene.md) is chosen so that this
 * never fires; it is the last line, should a case slip past it: the model
 * never writes a non-finite value silently. */
dr_status render_result_check_finite(const dr_render_result *r, const char *scene_name,
                                     dr_error *err);
/* Sets an attribute, replacing the value of one already there (e.g. the
 * spp a target-noise render ended with). */
dr_status render_result_set_attr(dr_render_result *result, const char *name, const char *value,
                                 dr_error *err);

/* An attribute's value; NULL when the result has none of that name. */
const char *render_result_attr(const dr_render_result *result, const char *name);

/* **Relative noise** (docs/model.md §13): the root-mean-square standard
 * error of the pixel means (the variance planes) over the mean beauty,
 * R, G and B together; 0 without variance planes (one sample) or light. */
double render_result_relative_noise(const dr_render_result *result);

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
