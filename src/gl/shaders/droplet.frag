// droplet.frag — one droplet layer of docs/model.md §8 (dr_droplet_layer,
// droplet_layer.glsl) written to the targets of DR_GL_TARGET_TABLE
// (include/dropref/dr_tables.h): target PL_TARGET_<T> holds term <T> in .rgb
// (PL_TARGET_NORMAL the world outer normal), and its .a what the table says:
// τ.r, τ.g, τ.b, the view depth, the droplet index, 1 = covered, 1. The view
// ray is the model's ray of this pass's sample. The normal is the normalised
// interpolated offset of the tessellated cap (the paper's), or with
// PL_EXACT_NORMAL the outer normal where that ray enters the sphere.
//
// PL_IMPOSTOR: the fragment belongs to the impostor quad (impostor.geom);
// it is covered when the ray meets the sphere (drk_sphere_front_hit, as the
// oracle) at a view depth within [near, far] — and, with the view-axis
// hemisphere silhouette (PL_POLE_AXIS), on the pole's side — and writes
// that hit's window depth, which is never nearer than the quad
// (conservative depth, GLSL 4.20; an older context simply loses early z).
// @libraries: pipeline.glsl environment.glsl droplet_layer.glsl
#if PL_PEEL
uniform sampler2D u_prev_depth; // window depth of the last peel
#endif

#if PL_IMPOSTOR
#if __VERSION__ >= 420
layout(depth_greater) out float gl_FragDepth;
#endif
#else
in vec3 pl_offset;
#endif
flat in vec4 pl_sphere;
flat in uint pl_id;

// Target t at location t; the term targets sit at their term index.
layout(location = 0) out vec4 o_target[PL_TARGET_COUNT];

void main()
{
#if PL_IMPOSTOR || !PL_COUNT_ONLY
    vec3 origin, dir;
    dr_camera_ray(pl_image_point(gl_FragCoord.xy), origin, dir);
    float radius = pl_sphere.w;
#endif
#if PL_IMPOSTOR
    drk_sphere_hit front = drk_sphere_front_hit(origin, dir, pl_sphere.xyz, radius);
    if (!front.met)
        discard;
    float t = front.t;
    vec3 hit = (origin - pl_sphere.xyz) + t * dir; // offset from the centre
    vec3 point = origin + t * dir;
    float depth = pl_view_depth(point);
    if (!(depth >= u_near && depth <= u_far))
        discard; // clipped as GL clips, and as the oracle's camera ray
#if PL_POLE_AXIS
    if (dot(hit, pl_pole(pl_sphere.xyz)) < 0.0)
        discard; // the hemisphere silhouette of the view-axis pole (docs/model.md §3)
#endif
    vec2 unused_pixel;
    bool unused_front;
    float window_depth = pl_window_depth(point, unused_pixel, unused_front);
    gl_FragDepth = window_depth;
#else
    float window_depth = gl_FragCoord.z;
#endif
#if PL_PEEL
    if (window_depth <= texelFetch(u_prev_depth, ivec2(gl_FragCoord.xy), 0).r)
        discard;
#endif
    for (int k = 0; k < PL_TARGET_COUNT; k++)
        o_target[k] = vec4(0.0);
#if PL_COUNT_ONLY
    o_target[PL_ALPHA_DROPLET_INDEX].a = float(pl_id);
    o_target[PL_ALPHA_COVERED].a = 1.0;
#else
#if PL_IMPOSTOR
    vec3 normal = normalize(hit);
#elif PL_EXACT_NORMAL
    drk_sphere_hit front = drk_sphere_front_hit(origin, dir, pl_sphere.xyz, radius);
    bool met = front.met;
    float t = front.t;
    // A fragment of the inscribed polygon always meets the sphere, up to
    // rounding at the rim: there the closest approach stands in.
    vec3 f = origin - pl_sphere.xyz;
    vec3 hit = met ? f + t * dir : f - dot(f, dir) * dir;
    vec3 normal = normalize(hit);
    float depth = pl_view_depth(pl_sphere.xyz + hit);
#else
    vec3 normal = normalize(pl_offset);
    float depth = pl_view_depth(pl_sphere.xyz + pl_offset);
#endif
    dr_droplet_shading_t sh = dr_droplet_layer(radius, normal, dir);
    for (int q = 0; q < DR_TERM_BACKGROUND; q++)
        o_target[q].rgb = sh.term[q];
    o_target[PL_TARGET_NORMAL].rgb = normal;
    o_target[PL_ALPHA_TAU_R].a = sh.transmittance.r;
    o_target[PL_ALPHA_TAU_G].a = sh.transmittance.g;
    o_target[PL_ALPHA_TAU_B].a = sh.transmittance.b;
    o_target[PL_ALPHA_VIEW_DEPTH].a = depth;
    o_target[PL_ALPHA_DROPLET_INDEX].a = float(pl_id);
    o_target[PL_ALPHA_COVERED].a = 1.0;
    o_target[PL_ALPHA_ONE].a = 1.0;
#endif
}
