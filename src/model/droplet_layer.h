/* droplet_layer.h — one droplet layer of docs/model.md §8: the six terms and
 * the droplet's transmittance, computed through src/optics only. */
#ifndef DROPREF_MODEL_DROPLET_LAYER_H
#define DROPREF_MODEL_DROPLET_LAYER_H

#include "dropref/dr_render.h"
#include "dropref/dr_scene.h"
#include "render_env.h"

typedef struct droplet_model {
    const dr_liquid *liquid;
    dr_vec3 light_dir;    /* L, unit propagation direction */
    dr_rgb light_rgb;     /* E */
    uint32_t effects;     /* dr_effect bits */
    int entry_iterations; /* DR_ENTRY_EXACT for the oracle */
    const render_env *env;
} droplet_model;

typedef struct droplet_shading {
    dr_rgb term[DR_TERM_COUNT]; /* DR_TERM_BACKGROUND is never set here */
    dr_rgb transmittance;       /* τ = T · T · B (§8) */
} droplet_shading;

/* **Droplet layer** (docs/model.md §8): shades the front hit of a view ray
 * (unit direction view_dir) on a droplet of radius `radius` whose outer
 * normal at the hit is `normal`. GLSL: dr_droplet_layer in droplet.frag. */
void dr_droplet_layer(const droplet_model *model, double radius, dr_vec3 normal,
                      dr_vec3 view_dir, droplet_shading *out);

#endif
