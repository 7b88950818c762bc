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
    dr_camera_rays rays; /* the camera's ray set-up, done once */
} render_ctx;

/* The clipped primary ray through continuous pixel point (px, py): t from the
 * near to the far plane, as GL clips. */
dr_ray render_primary_ray(const render_ctx *c, double px, double py);

/* What a view ray meets: the nearest opaque surface and the droplet layers
 * in front of it, in depth order. */
typedef struct ray_hits {
    int hit_opaque;
    dr_opaque_hit opaque;
    int count;
    dr_droplet_hit hits[RENDER_MAX_LAYERS];
} ray_hits;

/* Traces up to `layers` droplet layers (≤ RENDER_MAX_LAYERS). */
void trace_ray(const render_ctx *c, const dr_ray *ray, int layers, ray_hits *h);

/* The layers that must be traced for shading: one when env_refraction is on
 * (τ' = 0, nothing behind the first droplet is seen), K otherwise. */
int shading_layers(const render_ctx *c);

/* What one view ray sees (docs/model.md §9). */
typedef struct ray_radiance {
    dr_rgb term[TERM_COUNT]; /* weighted per-term radiance; beauty is their sum */
    int covered;             /* a droplet was hit */
} ray_radiance;

/* Shades the first shading_layers(c) layers of h over the background. */
void composite_ray(const render_ctx *c, const dr_ray *ray, const ray_hits *h, ray_radiance *out);

#endif
