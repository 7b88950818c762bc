/* render_env.h — the environment of docs/model.md §10: its images loaded
 * once, and the environment lookup env(d). */
#ifndef DROPREF_RENDER_ENV_H
#define DROPREF_RENDER_ENV_H

#include "dropref/dr_error.h"
#include "dropref/dr_image.h"
#include "dropref/dr_scene.h"

typedef struct render_env {
    dr_environment_type type;
    dr_rgb color;                          /* constant */
    dr_sky sky;                            /* sky */
    dr_float_image faces[DR_CUBE_FACE_COUNT]; /* cubemap */
    dr_float_image latlong;                /* latlong */
} render_env;

/* Loads the images an environment refers to. On failure *env holds nothing
 * to free. */
dr_status render_env_init(render_env *env, const dr_environment *desc, dr_error *err);
void render_env_release(render_env *env);

/* **Environment lookup** (docs/model.md §10): env(d) for a unit direction d.
 * GLSL: dr_environment_lookup in environment.glsl. */
dr_rgb dr_environment_lookup(const render_env *env, dr_vec3 d);

/* **Sky radiance** (docs/model.md §10), world +y up, d unit:
 *   d.y >= 0: horizon + (zenith − horizon) · sqrt(d.y);  d.y < 0: ground;
 *   plus sun_radiance where angle(d, sun_direction) <= the sun's angular
 *   radius. GLSL: dr_sky_radiance in environment.glsl. */
dr_rgb dr_sky_radiance(const dr_sky *sky, dr_vec3 d);

#endif
