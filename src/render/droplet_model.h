/* droplet_model.h — one droplet layer of docs/model.md §8: the six terms and
 * the droplet's transmittance, computed through src/optics only. */
#ifndef DROPREF_RENDER_DROPLET_MODEL_H
#define DROPREF_RENDER_DROPLET_MODEL_H

#include "dropref/dr_scene.h"
#include "environment.h"

/* The image's term layers, in the order of docs/model.md §8–§9. */
typedef enum render_term {
    TERM_FRONT_DIFFUSE = 0,
    TERM_FRONT_SPECULAR,
    TERM_BACK_DIFFUSE,
    TERM_BACK_SPECULAR,
    TERM_ENV_REFLECTION,
    TERM_ENV_REFRACTION,
    TERM_BACKGROUND,
    TERM_COUNT
} render_term;

extern const char *const render_term_names[TERM_COUNT];

typedef struct droplet_model {
    const dr_liquid *liquid;
    dr_vec3 light_dir;    /* L, unit propagation direction */
    dr_rgb light_rgb;     /* E */
    uint32_t effects;     /* dr_effect bits */
    int entry_iterations; /* DR_ENTRY_EXACT for the oracle */
    const render_env *env;
} droplet_model;

typedef struct droplet_shading {
    dr_rgb term[TERM_COUNT]; /* TERM_BACKGROUND is never set here */
    dr_rgb transmittance;    /* τ = T · T · B (§8) */
} droplet_shading;

/* Shades the front hit of a view ray (unit direction view_dir) on a droplet
 * of radius `radius` whose outer normal at the hit is `normal`. */
void droplet_model_shade(const droplet_model *model, double radius, dr_vec3 normal,
                         dr_vec3 view_dir, droplet_shading *out);

#endif
