/* render_sampler.h — counter-based sample positions (docs/model.md §11): a sample
 * is a pure function of (pixel, sample index, seed), never of a thread. */
#ifndef DROPREF_RENDER_SAMPLER_H
#define DROPREF_RENDER_SAMPLER_H

#include <stdint.h>

typedef struct render_sampler {
    uint32_t spp;
    uint32_t grid_x, grid_y; /* grid_x · grid_y = spp */
    uint64_t seed;
} render_sampler;

void render_sampler_init(render_sampler *s, uint32_t spp, uint64_t seed);

/* The offset in [0,1)² inside pixel `pixel` of sample `k` (spp = 1: the
 * centre). */
void render_sampler_offset(const render_sampler *s, uint64_t pixel, uint32_t k,
                           double *ox, double *oy);

#endif
