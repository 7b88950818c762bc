// background.frag — env(D) where the view ray meets nothing opaque
// (docs/model.md §9); the view depth is the far plane there (§11).
// @libraries: pipeline.glsl environment.glsl
layout(location = 0) out vec4 o_color;  // radiance, view depth
layout(location = 1) out vec4 o_normal; // world normal (0 here), unused
void main()
{
    vec3 origin, dir;
    dr_camera_ray(pl_image_point(gl_FragCoord.xy), origin, dir);
    o_color = vec4(dr_environment_lookup(dir), u_far);
    o_normal = vec4(0.0);
}
