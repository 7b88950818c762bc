/* render_internal.h — what every part of one render shares. */
#ifndef DROPREF_RENDER_INTERNAL_H
#define DROPREF_RENDER_INTERNAL_H

#include "dropref/dr_render.h"
#include "dropref/dr_trace.h"
#include "droplet_model.h"
#include "environment.h"
#include "sampler.h"

/* The scene layer bounds K by the same number. */
enum { RENDER_MAX_LAYERS = 256 };

typedef struct render_ctx {
    const dr_scene_data *scene;
    const dr_tracer *tracer;
    dr_silhouette silhouette;
    droplet_model model;
    render_env env;
    render_sampler sampler;
    int layers;        /* K */
    dr_vec3 forward;   /* the camera's unit view direction */
} render_ctx;

/* The clipped primary ray through continuous pixel point (px, py): t from the
 * near to the far plane, as GL clips. */
dr_ray render_primary_ray(const render_ctx *c, double px, double py);

/* What one view ray sees (docs/model.md §9). */
typedef struct ray_radiance {
    dr_rgb term[TERM_COUNT]; /* weighted per-term radiance; beauty is their sum */
    int covered;             /* a droplet was hit */
} ray_radiance;

void composite_ray(const render_ctx *c, const dr_ray *ray, ray_radiance *out);

#endif
