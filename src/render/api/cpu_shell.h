/* cpu_shell.h — the render of every CPU backend, around its per-sample
 * function.
 *
 * The shell builds what every CPU backend needs — the environment, the
 * tracer, the result with its channels and metadata — runs the samples of
 * every pixel on the plan's rows and threads (or the tiles a source hands
 * out), in one pass or in rounds until the image's relative noise reaches a
 * target, writes the beauty, variance, A and the backend's radiance layers
 * from the sums, the depth/normal/id/count layers from the pixel-centre ray
 * (docs/model.md §11), and the statistics. A backend gives a cpu_backend:
 * its context, and `sample`, which turns one camera sample into radiance per
 * layer (like pbrt-v4's ImageTileIntegrator and its EvaluatePixelSample).
 *
 * Every sample is a pure function of (scene, pixel, sample index, seed) and
 * each pixel's sums run over its samples in index order, so the bits are
 * the same for any thread count and tile size.
 *
 * A backend may also have a splat pass (cpu_backend.splat_*): a pass over
 * items other than pixels — the physical backend's droplets — whose
 * samples add radiance to the pixels they land in (docs/model.md §13
 * "Camera connections"). An item's samples take the pixel samples'
 * indices: a round of pixel samples k0 … k1 − 1 takes samples k0 … k1 − 1
 * of every item too, and a pixel's mean is (Σ its samples + Σ the splats
 * that land in it) / spp — a splat's value is one sample's estimate of the
 * pixel, as a pixel sample's is. The shell runs the splat pass row by row,
 * before the row's pixels are finished: the items whose splats may land in
 * the row, in index order, each sample in index order, keeping what lands
 * in the row. So every pixel's sums have one order, whatever the threads,
 * tiles or processes; an item whose splats span several rows is sampled
 * once per row (its samples are pure functions of (item, index, seed), so
 * each row sees the same ones). The variance layer adds the splats'
 * variance of the mean, estimated per item from its samples in each round.
 */
#ifndef DROPREF_RENDER_CPU_SHELL_H
#define DROPREF_RENDER_CPU_SHELL_H

#include <stdint.h>

#include "dropref/dr_stats.h"
#include "dropref/dr_trace.h"
#include "render_env.h"
#include "render_plan.h"
#include "render_result.h"

enum { CPU_MAX_COUNTERS = 8 };

/* What one view ray meets: the nearest opaque surface and the droplet
 * layers in front of it, in depth order (docs/model.md §9). */
typedef struct cpu_view_hits {
    int hit_opaque;
    dr_opaque_hit opaque;
    int count;
    dr_droplet_hit hits[DR_MAX_LAYERS];
} cpu_view_hits;

/* Traces up to `layers` droplet layers (≤ DR_MAX_LAYERS) of the plan's
 * silhouette in front of the nearest opaque surface. */
void cpu_trace_view(const dr_tracer *tracer, const render_plan *plan, const dr_ray *ray,
                    int layers, cpu_view_hits *h);

/* The surface normal turned to face a ray travelling along view_dir (the
 * tracer's normal follows the triangle's winding). */
dr_vec3 cpu_facing_normal(dr_vec3 normal, dr_vec3 view_dir);

/* Where one camera sample is. */
typedef struct cpu_sample_point {
    uint32_t i, j;   /* the pixel */
    size_t pixel;    /* j · width + i */
    uint32_t index;  /* the sample's index in its pixel, counted over every round */
    double px, py;   /* the continuous image point (pixel (i, j) covers [i, i+1] × [j, j+1]) */
} cpu_sample_point;

/* What one camera sample brings. */
typedef struct cpu_sample {
    dr_rgb layer[RENDER_MAX_LAYERS]; /* radiance per radiance layer; beauty is their sum */
    int covered;                     /* the first surface it meets is a droplet */
} cpu_sample;

/* What the shell built for the backend; outlives the backend's context. */
typedef struct cpu_setup {
    const render_plan *plan;
    const render_env *env;
    const render_env_sampler *env_sampler; /* CPU_ENV_LIGHT only, else NULL */
    const dr_tracer *tracer;
} cpu_setup;

/* How the environment is used. */
typedef enum cpu_env_use {
    /* looked up in directions (the method, docs/model.md §10) */
    CPU_ENV_LOOKUP = 0,
    /* a light: the sky's own sun is left out (the scene's light is the sun)
     * and an importance-sampling table is built (docs/model.md §13) */
    CPU_ENV_LIGHT = 1
} cpu_env_use;

/* Sampling in rounds (docs/model.md §13 "--target-noise"): target 0 is one
 * pass of the plan's spp. */
typedef struct cpu_rounds {
    double target_noise;
    uint32_t max_spp;
} cpu_rounds;

/* What the pixels came to, for the backend's own metadata and statistics. */
typedef struct cpu_outcome {
    uint32_t spp;          /* samples per pixel taken */
    int rounds;
    double relative_noise; /* docs/model.md §13, of the final image (0 at one sample) */
    double seconds;        /* the sampling loop */
    double splat_seconds;  /* the splat pass inside it: CPU seconds summed over the threads */
    uint64_t counters[CPU_MAX_COUNTERS];
} cpu_outcome;

/* One splat: radiance into the pixel holding the continuous image point
 * (px, py), in radiance layer `layer`. */
typedef struct cpu_splat {
    double px, py;
    int layer;
    dr_rgb value;
} cpu_splat;

/* The most splats one sample of one item may give. */
enum { CPU_MAX_SPLATS = 128 };

typedef struct cpu_backend {
    size_t context_size;
    cpu_env_use env_use;
    /* Per-thread counters the sample function adds to (summed over the
     * image); the names are their statistics keys ("render.rays" first). */
    int counter_count;
    const char *counter_names[CPU_MAX_COUNTERS];
    /* 1: sample() fills the pixel-centre hits when asked (one trace serves
     * both); 0: the shell traces the pixel-centre ray itself. */
    int fills_centre_hits;
    /* Fills the context (zeroed, context_size bytes) and the rounds. The
     * message names the scene. */
    dr_status (*init)(void *ctx, const cpu_setup *setup, cpu_rounds *rounds, dr_error *err);
    void (*release)(void *ctx); /* may be NULL */
    /* One camera sample. centre: NULL, or (the sample is the pixel centre
     * and fills_centre_hits) the hits of the pixel-centre ray to fill.
     * counters: this thread's, to add to. */
    void (*sample)(const void *ctx, const cpu_sample_point *point, cpu_sample *out,
                   cpu_view_hits *centre, uint64_t *counters);
    /* The splat pass (the comment at the top); splat_items NULL: none.
     * splat_items: how many items (after init). splat_rows: 0 when item's
     * splats land in no row (culled), else the rows [*first, *last] they may
     * land in (a bound; what lands elsewhere is dropped). splat_sample:
     * sample `index` of `item`, as it lands in row `row` (what lands in other
     * rows may be left out): writes at most CPU_MAX_SPLATS splats, returns
     * their count. */
    size_t (*splat_items)(const void *ctx);
    int (*splat_rows)(const void *ctx, size_t item, uint32_t *first, uint32_t *last);
    int (*splat_sample)(const void *ctx, size_t item, uint32_t index, uint32_t row,
                        cpu_splat *out, uint64_t *counters);
    /* After the pixels: the backend's own metadata and statistics (stats
     * may be NULL). May be NULL. */
    dr_status (*finish)(const void *ctx, const cpu_outcome *outcome, dr_image *result,
                        dr_stats *stats, dr_error *err);
} cpu_backend;

/* Renders the plan with backend b. */
dr_status cpu_shell_render(const render_plan *plan, const cpu_backend *b, dr_image **out,
                           dr_stats *stats, dr_error *err);

#endif
