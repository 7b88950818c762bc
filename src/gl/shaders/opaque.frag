// opaque.frag — an opaque surface of docs/model.md §9: its shading, view
// depth and normal.
// @libraries: pipeline.glsl environment.glsl
uniform vec3 u_albedo;
uniform vec3 u_light_dir; // L, propagation direction
uniform vec3 u_light_rgb; // E
in vec3 v_world;
flat in vec3 v_normal;
layout(location = 0) out vec4 o_color;  // radiance, view depth
layout(location = 1) out vec4 o_normal; // world normal facing the eye

// The surface normal turned to face a ray along dir (C: opaque_facing_normal).
vec3 pl_opaque_facing_normal(vec3 n, vec3 dir)
{
    return dot(n, dir) > 0.0 ? -n : n;
}

// **Opaque shading** (docs/model.md §9; C: dr_opaque_shade in
// src/model/opaque_shading.c): ρ (E max(0, −(L, N))/π + env(N)), N turned to
// face the view ray.
vec3 dr_opaque_shade(vec3 albedo, vec3 normal, vec3 dir)
{
    vec3 n = pl_opaque_facing_normal(normal, dir);
    float lambert = max(0.0, -dot(u_light_dir, n));
    vec3 irradiance = u_light_rgb * (lambert / DR_PI) + dr_environment_lookup(n);
    return albedo * irradiance;
}

void main()
{
    vec3 origin, dir;
    dr_camera_ray(pl_image_point(gl_FragCoord.xy), origin, dir);
    o_color = vec4(dr_opaque_shade(u_albedo, v_normal, dir), pl_view_depth(v_world));
    o_normal = vec4(pl_opaque_facing_normal(v_normal, dir), 1.0);
}
