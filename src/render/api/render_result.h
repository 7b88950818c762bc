/* render_result.h — building a dr_image from a render plan.
 *
 * Every backend's image has the channels of docs/model.md §9, §11 in one
 * order (beauty R G B A; variance.R/G/B when spp > 1; <layer>.R/G/B for each
 * of the backend's radiance layers, dr_backend_info.layers: the terms of
 * DR_TERM_TABLE or the path classes; depth.Z; normal.X/Y/Z; id.id;
 * layers.count) and the same metadata (effects, scene
 * hash, spp, seed, version, backend, silhouette, hemisphere pole, layers,
 * scene; frame for a frame of a time series, docs/scene.md "Frames"), both
 * decided here from the plan; a backend may add attributes of its own
 * after those (dr_image_set_attribute).
 */
#ifndef DROPREF_RENDER_RESULT_H
#define DROPREF_RENDER_RESULT_H

#include "dropref/dr_render.h"
#include "render_plan.h"

/* The term layers of docs/model.md §8–§9 (DR_TERM_TABLE), the radiance
 * layers of the method's backends. */
extern const char *const render_term_layers[DR_TERM_COUNT];

/* The most radiance layers a backend may have. */
enum { RENDER_MAX_LAYERS = 16 };

/* Where each channel's floats are (width·height each, row 0 at the top). */
typedef struct result_planes {
    float *beauty[4];   /* R G B A */
    float *variance[3]; /* NULL when spp = 1 */
    float *layer[RENDER_MAX_LAYERS][3]; /* the backend's radiance layers, in its order */
    float *depth, *normal[3], *id, *layer_count;
} result_planes;

/* A zeroed result with every channel and the common metadata of the plan.
 * Before anything is allocated, the result's planes and `host_planes` more
 * (float planes of the image's size the backend itself holds during the
 * render) are held to the scene's memory budget
 * (dr_scene_load_desc.max_memory_bytes, less what the droplets and meshes
 * took). Fails with DR_ERR_NOMEM naming the scene and the numbers. */
dr_status render_result_create(const render_plan *plan, size_t host_planes,
                               dr_image **out, result_planes *planes, dr_error *err);


/* Channel `index`'s floats, writable (NULL when out of range): for the
 * layers that put a result together from tiles rendered elsewhere (the MPI
 * gather, src/mpi/). */
float *render_result_channel_data(dr_image *result, size_t index);

/* The number of float channels render_result_create gives the plan. */
size_t render_result_plane_count(const render_plan *plan);

/* DR_OK when every value of every channel is finite; otherwise
 * DR_ERR_NONFINITE naming the scene, the channel and the first pixel (row 0
 * at the top). The scene's domain (docs/scene.md) is chosen so that this
 * never fires; it is the last line, should a case slip past it: no backend
 * writes a non-finite value silently (dr_render checks every result). */
dr_status render_result_check_finite(const dr_image *r, const char *scene_name,
                                     dr_error *err);


/* **Relative noise** (docs/model.md §13): the root-mean-square standard
 * error of the pixel means (the variance planes) over the mean beauty,
 * R, G and B together; 0 without variance planes (one sample) or light. */
double render_result_relative_noise(const dr_image *result);


/* The bytes of the float channels the result holds. */
size_t render_result_bytes(const dr_image *result);

/* Stores pixel p from its sums over spp samples (docs/model.md §11): the
 * mean of each of the `layers` radiance layers, the beauty mean, the
 * variance of that mean (spp > 1, the sample variance over spp) and the
 * covered fraction A. */
void result_finish_pixel(const result_planes *pl, size_t p, uint32_t spp, int layers,
                         const dr_rgb *layer_sum, dr_rgb beauty_sum, dr_rgb beauty_sq,
                         uint32_t covered);

/* The same with a splat pass's share (cpu_shell.h): layer_sum holds the
 * splats too; the beauty mean is (beauty_sum + splat_sum) / spp and the
 * variance of the mean the pixel samples' (from beauty_sum, beauty_sq)
 * plus splat_var / spp² (cpu_splat_row.var summed over the rounds). */
void result_finish_pixel_splat(const result_planes *pl, size_t p, uint32_t spp, int layers,
                               const dr_rgb *layer_sum, dr_rgb beauty_sum, dr_rgb beauty_sq,
                               uint32_t covered, dr_rgb splat_sum, dr_rgb splat_var);

#endif
