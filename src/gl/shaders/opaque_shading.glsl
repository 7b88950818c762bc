// opaque_shading.glsl — opaque surfaces of docs/model.md §9 (C:
// src/model/opaque_shading.c).
// @libraries: pipeline.glsl environment.glsl

// The surface normal turned to face a ray along dir (C: opaque_facing_normal).
vec3 pl_opaque_facing_normal(vec3 n, vec3 dir)
{
    return dot(n, dir) > 0.0 ? -n : n;
}

// **Opaque shading** (docs/model.md §9; C: dr_opaque_shade):
// ρ (E max(0, −(L, N))/π + env(N)), N turned to face the view ray.
vec3 dr_opaque_shade(vec3 albedo, vec3 normal, vec3 dir)
{
    vec3 n = pl_opaque_facing_normal(normal, dir);
    float lambert = max(0.0, -dot(u_light_dir, n));
    vec3 irradiance = u_light_rgb * (lambert / DR_PI) + dr_environment_lookup(n);
    return albedo * irradiance;
}
