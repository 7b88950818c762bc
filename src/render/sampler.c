/* sampler.c — stratified, jittered by a counter-based hash. */
#include "render_sampler.h"

/* splitmix64's finaliser: a bijective 64-bit mix. */
static uint64_t mix64(uint64_t x)
{
    x ^= x >> 30;
    x *= 0xBF58476D1CE4E5B9ull;
    x ^= x >> 27;
    x *= 0x94D049BB133111EBull;
    return x ^ (x >> 31);
}

static double unit_double(uint64_t bits) { return (double)(bits >> 11) * 0x1.0p-53; }

void render_sampler_init(render_sampler *s, uint32_t spp, uint64_t seed)
{
    s->spp = spp;
    s->seed = seed;
    /* The largest divisor of spp not above √spp: the squarest grid. */
    uint32_t gx = 1;
    for (uint32_t d = 1; (uint64_t)d * d <= spp; d++)
        if (spp % d == 0)
            gx = d;
    s->grid_x = gx;
    s->grid_y = spp / gx;
}

void render_sampler_offset(const render_sampler *s, uint64_t pixel, uint32_t k,
                           double *ox, double *oy)
{
    if (s->spp == 1) {
        *ox = 0.5;
        *oy = 0.5;
        return;
    }
    uint64_t h = mix64(mix64(mix64(s->seed + 0x9E3779B97F4A7C15ull) ^ pixel) + k);
    uint64_t h2 = mix64(h + 0x632BE59BD9B4E019ull);
    uint32_t cx = k % s->grid_x, cy = k / s->grid_x;
    *ox = (cx + unit_double(h)) / s->grid_x;
    *oy = (cy + unit_double(h2)) / s->grid_y;
}
