// opaque.frag — an opaque surface of docs/model.md §9: its shading
// (dr_opaque_shade, opaque_shading.glsl), view depth and normal.
// @libraries: pipeline.glsl environment.glsl opaque_shading.glsl
uniform vec3 u_albedo;
in vec3 v_world;
flat in vec3 v_normal;
layout(location = 0) out vec4 o_color;  // radiance, view depth
layout(location = 1) out vec4 o_normal; // world normal facing the eye

void main()
{
    vec3 origin, dir;
    dr_camera_ray(pl_image_point(gl_FragCoord.xy), origin, dir);
    o_color = vec4(dr_opaque_shade(u_albedo, v_normal, dir), pl_view_depth(v_world));
    o_normal = vec4(pl_opaque_facing_normal(v_normal, dir), 1.0);
}
