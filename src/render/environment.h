/* environment.h — the environment radiance env(d) of docs/model.md §10. */
#ifndef DROPREF_RENDER_ENVIRONMENT_H
#define DROPREF_RENDER_ENVIRONMENT_H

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

/* Loads the images an environment refers to, each decoded image held to
 * max_bytes (render_memory_left: what the scene left of its budget), and
 * checks them (environment_check.h). On failure *env holds nothing to free
 * and the message names the image's scene key. */
dr_status render_env_init(render_env *env, const dr_environment *desc, size_t max_bytes,
                          dr_error *err);
void render_env_release(render_env *env);

/* env(d) for a unit direction d. */
dr_rgb render_env_eval(const render_env *env, dr_vec3 d);

#endif
