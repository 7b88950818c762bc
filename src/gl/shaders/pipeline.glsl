// pipeline.glsl — what every stage of the droplet pipeline shares: the
// camera (docs/model.md §1, §11: the model's exact rays), the hemisphere
// pole, the droplet LOD level and the sphere screen bound (the sphere front
// hit of a view ray is the kernel drk_sphere_front_hit). The
// permutations (PL_*, src/gl/pipeline_permutations.h) default to 0 in the
// generated tables.glsl.

// The camera of this pass. u_view_proj is projection · view with the
// sample's jitter folded in (a translation in NDC that moves the sample
// point onto GL's pixel centre), so rasterisation samples the points the
// model traces.
uniform mat4 u_view_proj;
uniform vec2 u_viewport;      // width, height in pixels
uniform vec2 u_sample_offset; // the sample's position inside its pixel, [0,1)²
uniform vec3 u_eye;           // camera position, world
uniform vec3 u_cam_side;      // the view basis of gluLookAt
uniform vec3 u_cam_up;
uniform vec3 u_cam_forward;
uniform vec2 u_proj_scale;    // projection m[0], m[5]
uniform float u_near;
uniform float u_far;

// The scene's directional light (opaque and droplet shading).
uniform vec3 u_light_dir; // L, propagation direction, unit
uniform vec3 u_light_rgb; // E

// The image point (pixel (i, j) covers [i, i+1] × [j, j+1], row 0 at the
// top) of this pass's sample in the GL pixel that holds frag_xy (GL window
// coordinates, y up; image row j = height − 1 − GL row).
vec2 pl_image_point(vec2 frag_xy)
{
    return vec2(floor(frag_xy.x) + u_sample_offset.x,
                (u_viewport.y - 1.0 - floor(frag_xy.y)) + u_sample_offset.y);
}

// **Camera ray** (docs/scene.md; C: dr_camera_ray in src/scene/camera.c):
// the view ray through image point p.
void dr_camera_ray(vec2 p, out vec3 origin, out vec3 dir)
{
    float ndc_x = 2.0 * p.x / u_viewport.x - 1.0;
    float ndc_y = 1.0 - 2.0 * p.y / u_viewport.y;
    vec3 lateral = u_cam_side * (ndc_x / u_proj_scale.x) + u_cam_up * (ndc_y / u_proj_scale.y);
#if PL_CAMERA_ORTHO
    origin = u_eye + lateral + u_cam_forward * u_near;
    dir = u_cam_forward;
#else
    origin = u_eye;
    dir = normalize(lateral + u_cam_forward);
#endif
}

// View depth −z_view of a world point (docs/model.md §11 depth.Z).
float pl_view_depth(vec3 p)
{
    return dot(p - u_eye, u_cam_forward);
}

// The hemisphere pole of a droplet (docs/model.md §3).
vec3 pl_pole(vec3 centre)
{
#if PL_POLE_AXIS
    return -u_cam_forward;
#else
    return normalize(u_eye - centre);
#endif
}

uniform float u_lod_dp;   // Δp
uniform int u_lod_cap;    // GL_MAX_TESS_GEN_LEVEL

// **Droplet LOD level** (docs/model.md §2, §12; C: dr_droplet_lod in
// src/scene/droplet_lod.c): the LOD of sphere s (centre, radius) seen by
// this pass's camera — d the eye's distance to the outline, the tangent
// length sqrt(|E − C|² − R²) (1 orthographic), the projection's scale —
// with Δp and the cap.
drk_lod dr_droplet_lod(vec4 s)
{
#if PL_CAMERA_ORTHO
    float d = 1.0;
    bool ortho = true;
#else
    float d = drk_lod_outline_distance(length(s.xyz - u_eye), s.w);
    bool ortho = false;
#endif
    return dr_lod_compute(s.w, d, u_viewport, u_proj_scale, u_lod_dp, ortho, u_lod_cap);
}

// The window depth (GL's default depth range) of world point p, its GL
// window position and whether it lies in front of the eye.
float pl_window_depth(vec3 p, out vec2 pixel, out bool in_front)
{
    vec4 clip = u_view_proj * vec4(p, 1.0);
    in_front = clip.w > 0.0;
    vec3 ndc = clip.xyz / clip.w;
    pixel = (ndc.xy * 0.5 + 0.5) * u_viewport;
    return ndc.z * 0.5 + 0.5;
}

// **Sphere screen bound** (docs/model.md §12; C: dr_sphere_screen_bound in
// src/scene/sphere_bound.c): sphere s in this pass's view coordinates, and
// the kernel (src/optics/kernels/sphere.h).
drk_screen_bound dr_sphere_screen_bound(vec4 s)
{
    vec3 rel = s.xyz - u_eye;
    return drk_sphere_screen_bound(dot(rel, u_cam_side), dot(rel, u_cam_up),
                                   dot(rel, u_cam_forward), s.w, PL_CAMERA_ORTHO != 0);
}
