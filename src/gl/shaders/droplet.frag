// droplet.frag — one droplet layer of docs/model.md §8 (dr_droplet_layer,
// droplet_layer.glsl) written to the targets of DR_GL_TARGET_TABLE
// (include/dropref/dr_tables.h): target PL_TARGET_<T> holds term <T> in .rgb
// (PL_TARGET_NORMAL the world outer normal), and its .a what the table says:
// τ.r, τ.g, τ.b, the view depth, the droplet index, 1 = covered, 1. The view
// ray is the model's ray of this pass's sample. The normal is the normalised
// interpolated hemisphere offset (the paper's), or with PL_EXACT_NORMAL the
// outer normal where that ray enters the sphere.
// @libraries: pipeline.glsl environment.glsl droplet_layer.glsl
#if PL_PEEL
uniform sampler2D u_prev_depth; // window depth of the last peel
#endif

in vec3 pl_offset;
flat in vec4 pl_sphere;
flat in uint pl_id;

// Target t at location t; the term targets sit at their term index.
layout(location = 0) out vec4 o_target[PL_TARGET_COUNT];

void main()
{
#if PL_PEEL
    if (gl_FragCoord.z <= texelFetch(u_prev_depth, ivec2(gl_FragCoord.xy), 0).r)
        discard;
#endif
    for (int k = 0; k < PL_TARGET_COUNT; k++)
        o_target[k] = vec4(0.0);
#if PL_COUNT_ONLY
    o_target[PL_ALPHA_DROPLET_INDEX].a = float(pl_id);
    o_target[PL_ALPHA_COVERED].a = 1.0;
#else
    vec3 origin, dir;
    dr_camera_ray(pl_image_point(gl_FragCoord.xy), origin, dir);
    float radius = pl_sphere.w;
#if PL_EXACT_NORMAL
    float t;
    bool met = dr_sphere_front_t(origin, dir, pl_sphere.xyz, radius, t);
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
