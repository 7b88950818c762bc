/* opaque_shading.h — opaque surfaces and the background (docs/model.md §9). */
#ifndef DROPREF_MODEL_OPAQUE_SHADING_H
#define DROPREF_MODEL_OPAQUE_SHADING_H

#include "dropref/dr_scene.h"
#include "render_env.h"

/* The surface normal turned to face a ray travelling along view_dir (the
 * tracer's normal follows the triangle's winding). */
dr_vec3 opaque_facing_normal(dr_vec3 normal, dr_vec3 view_dir);

/* **Opaque shading** (docs/model.md §9): Lambert lit by the directional
 * light plus env(N) as ambient, ρ (E max(0, −(L, N))/π + env(N)), N turned
 * to face the viewer. GLSL: dr_opaque_shade in opaque.frag. */
dr_rgb dr_opaque_shade(const dr_light *light, const render_env *env, dr_rgb albedo,
                       dr_vec3 normal, dr_vec3 view_dir);

#endif
