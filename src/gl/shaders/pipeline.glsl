// pipeline.glsl — what every stage of the droplet pipeline shares: the
// permutation defaults of the pipeline, the camera (docs/model.md §1, §11:
// the oracle's exact rays) and the sphere hit of a view ray.
//
// Permutations (set by src/gl/pipeline_programs.c, 0 when absent):
//   PL_CAMERA_ORTHO  orthographic camera (else perspective)
//   PL_POLE_AXIS     hemisphere pole = −view axis (orthographic, or
//                    render.hemisphere_pole = "view_axis"); else toward the eye
//   PL_ENV           environment type: 0 constant, 1 cubemap, 2 lat-long, 3 sky
//   PL_EXACT_NORMAL  the fragment normal from the view ray ∩ sphere
//   PL_PEEL          depth peeling: discard what is not behind the last layer
//   PL_COUNT_ONLY    a peel that only counts layers (no shading)
//   PL_CASCADE       the culling pass tests against the previous layer
//   PL_LOD_CULL      the culling pass drops droplets below LOD tolerance
#ifndef PL_CAMERA_ORTHO
#define PL_CAMERA_ORTHO 0
#endif
#ifndef PL_POLE_AXIS
#define PL_POLE_AXIS 0
#endif
#ifndef PL_ENV
#define PL_ENV 0
#endif
#ifndef PL_EXACT_NORMAL
#define PL_EXACT_NORMAL 0
#endif
#ifndef PL_PEEL
#define PL_PEEL 0
#endif
#ifndef PL_COUNT_ONLY
#define PL_COUNT_ONLY 0
#endif
#ifndef PL_CASCADE
#define PL_CASCADE 0
#endif
#ifndef PL_LOD_CULL
#define PL_LOD_CULL 0
#endif

// The camera of this pass. u_view_proj is projection · view with the
// sample's jitter folded in (a translation in NDC that moves the sample
// point onto GL's pixel centre), so rasterisation samples the points the
// oracle traces.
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

// dr_camera_ray for the image point of the GL pixel that holds frag_xy
// (GL window coordinates, y up; image row j = height − 1 − GL row).
void pl_camera_ray(vec2 frag_xy, out vec3 origin, out vec3 dir)
{
    float px = floor(frag_xy.x) + u_sample_offset.x;
    float py = (u_viewport.y - 1.0 - floor(frag_xy.y)) + u_sample_offset.y;
    float ndc_x = 2.0 * px / u_viewport.x - 1.0;
    float ndc_y = 1.0 - 2.0 * py / u_viewport.y;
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

// The entering intersection of a ray with a sphere (centre c, radius r):
// the ray parameter, or −1 when it misses. Solved on the offset from the
// centre (Real-Time Rendering's robust form: b² − c from the closest
// approach, not the textbook discriminant, which cancels).
float pl_sphere_front_t(vec3 origin, vec3 dir, vec3 c, float r)
{
    vec3 f = origin - c;
    float b = -dot(f, dir);
    vec3 closest = f + b * dir;
    float h = r * r - dot(closest, closest);
    if (h < 0.0)
        return -1.0;
    return b - sqrt(h);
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

// The level the TCS emits; bound_holds = the uncapped level fits the cap.
int pl_lod_level(vec4 s, out bool bound_holds, out bool below_tolerance)
{
#if PL_CAMERA_ORTHO
    float d = 1.0;
    bool ortho = true;
#else
    float d = length(s.xyz - u_eye);
    bool ortho = false;
#endif
    float alpha = dr_lod_alpha(s.w, d, u_viewport, u_proj_scale, u_lod_dp, ortho, below_tolerance);
    int level = dr_lod_bound_keeping_level(alpha);
    bound_holds = level <= u_lod_cap;
    return min(level, u_lod_cap);
}
