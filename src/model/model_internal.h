/* model_internal.h — what the files of the model backend share. */
#ifndef DROPREF_MODEL_INTERNAL_H
#define DROPREF_MODEL_INTERNAL_H

#include "dropref/dr_render.h"
#include "dropref/dr_trace.h"
#include "droplet_layer.h"
#include "model_backend.h"
#include "render_env.h"
#include "render_plan.h"

typedef struct model_ctx {
    const render_plan *plan;
    const dr_scene_data *scene;
    const dr_tracer *tracer;
    droplet_model model;
    render_env env;
} model_ctx;

/* What a view ray meets: the nearest opaque surface and the droplet layers
 * in front of it, in depth order. */
typedef struct ray_hits {
    int hit_opaque;
    dr_opaque_hit opaque;
    int count;
    dr_droplet_hit hits[DR_MAX_LAYERS];
} ray_hits;

/* Traces up to `layers` droplet layers (≤ DR_MAX_LAYERS). */
void trace_ray(const model_ctx *c, const dr_ray *ray, int layers, ray_hits *h);

/* What one view ray sees (docs/model.md §9). */
typedef struct ray_radiance {
    dr_rgb term[DR_TERM_COUNT]; /* weighted per-term radiance; beauty is their sum */
    int covered;                /* a droplet was hit */
} ray_radiance;

/* Shades the first plan->shaded_layers layers of h over the background. */
void composite_ray(const model_ctx *c, const dr_ray *ray, const ray_hits *h, ray_radiance *out);

#endif
