/* model_internal.h — what the files of the model backend share. */
#ifndef DROPREF_MODEL_INTERNAL_H
#define DROPREF_MODEL_INTERNAL_H

#include "cpu_shell.h"
#include "dropref/dr_render.h"
#include "droplet_layer.h"

typedef struct model_ctx {
    const render_plan *plan;
    const dr_scene_data *scene;
    const dr_tracer *tracer;
    const render_env *env;
    droplet_model model;
} model_ctx;

/* What one view ray sees (docs/model.md §9). */
typedef struct ray_radiance {
    dr_rgb term[DR_TERM_COUNT]; /* weighted per-term radiance; beauty is their sum */
    int covered;                /* a droplet was hit */
} ray_radiance;

/* Shades the first plan->shaded_layers layers of h over the background. */
void composite_ray(const model_ctx *c, const dr_ray *ray, const cpu_view_hits *h,
                   ray_radiance *out);

#endif
