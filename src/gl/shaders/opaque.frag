// opaque.frag — opaque shading of docs/model.md §9:
// ρ (E max(0, −(L, N))/π + env(N)), N turned to face the view ray.
// @libraries: pipeline.glsl environment.glsl
uniform vec3 u_albedo;
uniform vec3 u_light_dir; // L, propagation direction
uniform vec3 u_light_rgb; // E
in vec3 v_world;
flat in vec3 v_normal;
layout(location = 0) out vec4 o_color;  // radiance, view depth
layout(location = 1) out vec4 o_normal; // world normal facing the eye
void main()
{
    vec3 origin, dir;
    pl_camera_ray(gl_FragCoord.xy, origin, dir);
    vec3 n = v_normal;
    if (dot(n, dir) > 0.0)
        n = -n;
    float lambert = max(0.0, -dot(u_light_dir, n));
    vec3 irradiance = u_light_rgb * (lambert / DR_PI) + env_radiance(n);
    o_color = vec4(u_albedo * irradiance, pl_view_depth(v_world));
    o_normal = vec4(n, 1.0);
}
