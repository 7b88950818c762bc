/* render_env.h — the environment of docs/model.md §10: its images loaded
 * once, and the environment lookup env(d). */
#ifndef DROPREF_RENDER_ENV_H
#define DROPREF_RENDER_ENV_H

#include "dropref/dr_error.h"
#include "dropref/dr_image.h"
#include "dropref/dr_scene.h"
#include "image_budget.h"

typedef struct render_env {
    dr_environment_type type;
    dr_rgb color;                          /* constant */
    dr_sky sky;                            /* sky */
    dr_float_image faces[DR_CUBE_FACE_COUNT]; /* cubemap */
    dr_float_image latlong;                /* latlong */
} render_env;

/* Loads the images an environment refers to, each decoded image held to
 * max_bytes (render_memory_left: what the scene left of its budget), and
 * checks them (environment_check.h). On failure *env holds nothing to free
 * and the message names the image's scene key (the caller adds the scene). */
dr_status render_env_init(render_env *env, const dr_environment *desc, size_t max_bytes,
                          dr_error *err);
void render_env_release(render_env *env);

/* **Environment lookup** (docs/model.md §10): env(d) for a unit direction d.
 * GLSL: dr_environment_lookup in environment.glsl. */
dr_rgb dr_environment_lookup(const render_env *env, dr_vec3 d);

/* **Sky radiance** (docs/model.md §10), world +y up, d unit:
 *   d.y >= 0: horizon + (zenith − horizon) · sqrt(d.y);  d.y < 0: ground;
 *   plus sun_radiance where angle(d, sun_direction) <= the sun's angular
 *   radius. GLSL: dr_sky_radiance in environment.glsl. */
dr_rgb dr_sky_radiance(const dr_sky *sky, dr_vec3 d);

/* **Environment sampling** (docs/model.md §13): directions drawn with a
 * density that follows the environment, built once per render. The
 * lat-long cells (u, v of §10's lat-long map, v = 0 up) carry the mean of
 * (r + g + b)/3 over 4 × 4 lookups; a cell is picked in proportion to that
 * mean times its solid angle, a direction uniformly (in solid angle) inside
 * it; a fraction `uniform` of the samples is uniform on the sphere, so the
 * density is positive wherever the environment can be, and the estimate is
 * unbiased whatever the table misses. A constant environment is sampled
 * uniformly. */
typedef struct render_env_sampler {
    int width, height;  /* cells; 0 for uniform-only */
    double *cdf;        /* width·height + 1 cumulative cell probabilities */
    double uniform;     /* fraction of uniform samples, in (0, 1] */
} render_env_sampler;

dr_status render_env_sampler_init(render_env_sampler *s, const render_env *env, dr_error *err);
void render_env_sampler_release(render_env_sampler *s);

/* A direction from three uniform numbers in [0, 1); *pdf its density per
 * unit solid angle (> 0). */
dr_vec3 render_env_sample(const render_env_sampler *s, double u1, double u2, double u3,
                          double *pdf);

/* The density render_env_sample has at the unit direction d. */
double render_env_pdf(const render_env_sampler *s, dr_vec3 d);

#endif
