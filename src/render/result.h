/* result.h — the channels a render produces (internal layout of
 * dr_render_result). */
#ifndef DROPREF_RENDER_RESULT_H
#define DROPREF_RENDER_RESULT_H

#include "dropref/dr_render.h"
#include "droplet_model.h"

enum { RESULT_MAX_CHANNELS = 48, RESULT_MAX_ATTRS = 16 };

struct dr_render_result {
    int width, height;
    size_t channel_count;
    char *names[RESULT_MAX_CHANNELS];
    float *data[RESULT_MAX_CHANNELS];
    size_t attr_count;
    char *attr_names[RESULT_MAX_ATTRS];
    char *attr_values[RESULT_MAX_ATTRS];
    dr_render_stats stats;
};

/* The channels of docs/model.md §9, §11, in their order (both backends). */
typedef struct result_planes {
    float *beauty[4];   /* R G B A */
    float *variance[3]; /* NULL when spp = 1 */
    float *term[TERM_COUNT][3];
    float *depth, *normal[3], *id, *layer_count;
} result_planes;

/* The number of channels result_add_planes adds (for the memory budget). */
size_t result_plane_count(uint32_t spp);

/* Adds every channel a render produces, zeroed; DR_ERR_NOMEM on failure. */
dr_status result_add_planes(dr_render_result *r, uint32_t spp, result_planes *pl);

/* Stores pixel p from its sums over spp samples (docs/model.md §11): the
 * mean of every term, the beauty mean, the variance of that mean (spp > 1,
 * the sample variance over spp) and the covered fraction A. */
void result_finish_pixel(const result_planes *pl, size_t p, uint32_t spp,
                         const dr_rgb term_sum[TERM_COUNT], dr_rgb beauty_sum, dr_rgb beauty_sq,
                         uint32_t covered);

/* Adds a zeroed channel; returns its data or NULL on allocation failure. */
float *result_add_channel(dr_render_result *r, const char *name);
/* Adds a string attribute (copied); returns 0 on allocation failure. */
int result_add_attr(dr_render_result *r, const char *name, const char *value);

#endif
