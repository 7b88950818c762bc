// droplet.frag — one droplet layer of docs/model.md §8 (the mirror of
// src/render/droplet_model.c), written to seven RGBA32F targets:
//   0..5  the six terms (front_diffuse, front_specular, back_diffuse,
//         back_specular, env_reflection, env_refraction) in .rgb;
//   .a:   τ.r, τ.g, τ.b (targets 0..2), view depth (3), droplet index (4),
//         1 = covered (5);
//   6     the world outer normal, 1.
// The view ray is the oracle's ray of this pass's sample. The normal is the
// normalised interpolated hemisphere offset (the paper's), or with
// PL_EXACT_NORMAL the outer normal where that ray enters the sphere.
// @libraries: pipeline.glsl environment.glsl
uniform float u_n;             // relative index
uniform vec3 u_absorption;     // χ per world unit
uniform vec3 u_diffuse;        // ρ
uniform float u_roughness;     // Beckmann m
uniform float u_specular_weight;
uniform vec3 u_light_dir;      // L
uniform vec3 u_light_rgb;      // E
uniform int u_entry_iterations; // DR_ENTRY_EXACT or Newton steps
#if PL_PEEL
uniform sampler2D u_prev_depth; // window depth of the last peel
#endif

in vec3 pl_offset;
flat in vec4 pl_sphere;
flat in uint pl_id;

layout(location = 0) out vec4 o_t0;
layout(location = 1) out vec4 o_t1;
layout(location = 2) out vec4 o_t2;
layout(location = 3) out vec4 o_t3;
layout(location = 4) out vec4 o_t4;
layout(location = 5) out vec4 o_t5;
layout(location = 6) out vec4 o_normal;

// Transmittance from outside at cosine c, or 1 with Fresnel off.
float pl_transmit(float c)
{
#if DR_EFFECT_FRESNEL
    return dr_fresnel_unpolarized(u_n, c, false).t;
#else
    return 1.0;
#endif
}

// Table 1, or all ones with Fresnel off.
vec2 pl_factors(int surface, int arrival, float t_view, float t_light)
{
#if DR_EFFECT_FRESNEL
    return dr_table1(surface, arrival, t_view, t_light);
#else
    return vec2(1.0);
#endif
}

// Diffuse and specular radiance at one point of outer normal m, direct or
// through every refracted path (docs/model.md §8 rows).
void pl_shade_point(int surface, float radius, vec3 m, vec3 to_viewer, float t_view,
                    bool want_d, bool want_s, inout vec3 diffuse, inout vec3 specular)
{
    vec3 kd = u_diffuse * u_light_rgb;
    vec3 ks = u_light_rgb * u_specular_weight;
    float lm = dot(u_light_dir, m);
    if (lm < 0.0) {
        vec3 to_light = -u_light_dir;
        vec2 f = pl_factors(surface, 0, t_view, pl_transmit(-lm));
        if (want_d)
            diffuse += kd * (dr_diffuse_lobe(m, to_light) * f.x);
        if (want_s)
            specular += ks * (dr_specular_lobe(m, to_light, to_viewer, u_roughness) * f.y);
        return;
    }
#if DR_EFFECT_LIGHT_REFRACTION
    dr_entry_path_t paths[4];
    int count = dr_entry_solve(u_n, u_light_dir, m, u_entry_iterations, paths);
    for (int i = 0; i < count; i++) {
#if DR_EFFECT_FRESNEL
        float t_path = paths[i].transmission;
#else
        float t_path = 1.0;
#endif
        vec2 f = pl_factors(surface, 1, t_view, t_path);
#if DR_EFFECT_ABSORPTION
        vec3 beer = dr_beer(u_absorption, radius * paths[i].len);
#else
        vec3 beer = vec3(1.0);
#endif
        vec3 to_light = -paths[i].chord_dir;
        if (want_d)
            diffuse += (kd * beer) * (dr_diffuse_lobe(m, to_light) * f.x);
        if (want_s)
            specular += (ks * beer) * (dr_specular_lobe(m, to_light, to_viewer, u_roughness) * f.y);
    }
#endif
}

void main()
{
#if PL_PEEL
    if (gl_FragCoord.z <= texelFetch(u_prev_depth, ivec2(gl_FragCoord.xy), 0).r)
        discard;
#endif
#if PL_COUNT_ONLY
    o_t0 = vec4(0.0);
    o_t1 = vec4(0.0);
    o_t2 = vec4(0.0);
    o_t3 = vec4(0.0);
    o_t4 = vec4(0.0, 0.0, 0.0, float(pl_id));
    o_t5 = vec4(0.0, 0.0, 0.0, 1.0);
    o_normal = vec4(0.0);
#else
    vec3 origin, dir;
    pl_camera_ray(gl_FragCoord.xy, origin, dir);
    float radius = pl_sphere.w;
#if PL_EXACT_NORMAL
    float t = pl_sphere_front_t(origin, dir, pl_sphere.xyz, radius);
    // A fragment of the inscribed polygon always meets the sphere, up to
    // rounding at the rim: there the closest approach stands in.
    vec3 f = origin - pl_sphere.xyz;
    vec3 hit = t >= 0.0 ? f + t * dir : f - dot(f, dir) * dir;
    vec3 normal = normalize(hit);
#else
    vec3 normal = normalize(pl_offset);
#endif
    dr_view_chord_t chord = dr_view_refract(u_n, dir, normal);
    float t_view = pl_transmit(chord.cos_i);
#if DR_EFFECT_ABSORPTION
    vec3 beer_view = dr_beer(u_absorption, radius * chord.chord);
#else
    vec3 beer_view = vec3(1.0);
#endif
    vec3 tau = beer_view * (t_view * t_view);

    vec3 front_d = vec3(0.0), front_s = vec3(0.0);
#if DR_EFFECT_FRONT_DIFFUSE || DR_EFFECT_FRONT_SPECULAR
    pl_shade_point(0, radius, normal, -dir, t_view, DR_EFFECT_FRONT_DIFFUSE != 0,
                   DR_EFFECT_FRONT_SPECULAR != 0, front_d, front_s);
#endif
    vec3 back_d = vec3(0.0), back_s = vec3(0.0);
#if DR_EFFECT_BACK_DIFFUSE || DR_EFFECT_BACK_SPECULAR
    pl_shade_point(1, radius, chord.exit_normal, -chord.inside_dir, t_view,
                   DR_EFFECT_BACK_DIFFUSE != 0, DR_EFFECT_BACK_SPECULAR != 0, back_d, back_s);
    back_d *= beer_view;
    back_s *= beer_view;
#endif
    vec3 env_refl = vec3(0.0);
#if DR_EFFECT_ENV_REFLECTION
#if DR_EFFECT_FRESNEL
    float r_view = 1.0 - t_view;
#else
    float r_view = 1.0;
#endif
    env_refl = env_radiance(reflect(dir, normal)) * r_view;
#endif
    vec3 env_refr = vec3(0.0);
#if DR_EFFECT_ENV_REFRACTION
    env_refr = env_radiance(chord.exit_dir) * tau;
#endif
#if PL_EXACT_NORMAL
    float depth = pl_view_depth(pl_sphere.xyz + hit);
#else
    float depth = pl_view_depth(pl_sphere.xyz + pl_offset);
#endif
    o_t0 = vec4(front_d, tau.r);
    o_t1 = vec4(front_s, tau.g);
    o_t2 = vec4(back_d, tau.b);
    o_t3 = vec4(back_s, depth);
    o_t4 = vec4(env_refl, float(pl_id));
    o_t5 = vec4(env_refr, 1.0);
    o_normal = vec4(normal, 1.0);
#endif
}
