// droplet_layer.glsl — one droplet layer of docs/model.md §8 (C:
// src/model/droplet_layer.c): the six terms and the droplet's transmittance,
// through the optics kernels and optics.glsl only.
// @libraries: pipeline.glsl environment.glsl
uniform float u_n;             // relative index
uniform vec3 u_absorption;     // χ per world unit
uniform vec3 u_diffuse;        // ρ
uniform float u_roughness;     // Beckmann m
uniform float u_specular_weight;
uniform int u_entry_iterations; // DR_ENTRY_EXACT or Newton steps

// The six terms and τ of one droplet layer (C: droplet_shading).
struct dr_droplet_shading_t {
    vec3 term[DR_TERM_BACKGROUND]; // DR_TERM_FRONT_DIFFUSE .. DR_TERM_ENV_REFRACTION
    vec3 transmittance;            // τ = T · T · B
};

// Transmittance from outside at cosine c, or 1 with Fresnel off.
float pl_transmit(float c)
{
#if DR_EFFECT_FRESNEL
    return drk_fresnel_unpolarized(u_n, c, false).t;
#else
    return 1.0;
#endif
}

// Table 1, or all ones with Fresnel off.
drk_factors pl_factors(bool back, bool refracted, float t_view, float t_light)
{
#if DR_EFFECT_FRESNEL
    return drk_table1(back, refracted, t_view, t_light);
#else
    return drk_factors(1.0, 1.0);
#endif
}

// Diffuse and specular radiance at one point of outer normal m, direct or
// through every refracted path (docs/model.md §8 rows).
void pl_shade_point(bool back, float radius, vec3 m, vec3 to_viewer, float t_view,
                    bool want_d, bool want_s, inout vec3 diffuse, inout vec3 specular)
{
    vec3 kd = u_diffuse * u_light_rgb;
    vec3 ks = u_light_rgb * u_specular_weight;
    float lm = dot(u_light_dir, m);
    if (lm < 0.0) {
        vec3 to_light = -u_light_dir;
        drk_factors f = pl_factors(back, false, t_view, pl_transmit(-lm));
        if (want_d)
            diffuse += kd * (drk_diffuse_lobe(m, to_light) * f.diffuse);
        if (want_s)
            specular += ks * (drk_specular_lobe(m, to_light, to_viewer, u_roughness) * f.specular);
        return;
    }
#if DR_EFFECT_LIGHT_REFRACTION
    drk_entry_paths paths = drk_entry_solve(u_n, u_light_dir, m, u_entry_iterations);
    for (int i = 0; i < paths.count; i++) {
        drk_entry_path p = paths.paths[i];
#if DR_EFFECT_FRESNEL
        float t_path = p.transmission;
#else
        float t_path = 1.0;
#endif
        drk_factors f = pl_factors(back, true, t_view, t_path);
#if DR_EFFECT_ABSORPTION
        vec3 beer = dr_beer(u_absorption, radius * p.path_length);
#else
        vec3 beer = vec3(1.0);
#endif
        vec3 to_light = -p.chord_dir;
        if (want_d)
            diffuse += (kd * beer) * (drk_diffuse_lobe(m, to_light) * f.diffuse);
        if (want_s)
            specular += (ks * beer) * (drk_specular_lobe(m, to_light, to_viewer, u_roughness) *
                                       f.specular);
    }
#endif
}

// **Droplet layer** (docs/model.md §8): the front hit of a view ray (unit
// direction dir) on a droplet of radius `radius` with outer normal `normal`.
dr_droplet_shading_t dr_droplet_layer(float radius, vec3 normal, vec3 dir)
{
    dr_droplet_shading_t out_;
    for (int q = 0; q < DR_TERM_BACKGROUND; q++)
        out_.term[q] = vec3(0.0);
    drk_view_chord chord = dr_view_refract(u_n, dir, normal);
    float t_view = pl_transmit(chord.cos_i);
#if DR_EFFECT_ABSORPTION
    vec3 beer_view = dr_beer(u_absorption, radius * chord.chord);
#else
    vec3 beer_view = vec3(1.0);
#endif
    out_.transmittance = beer_view * (t_view * t_view);
#if DR_EFFECT_FRONT_DIFFUSE || DR_EFFECT_FRONT_SPECULAR
    pl_shade_point(false, radius, normal, -dir, t_view, DR_EFFECT_FRONT_DIFFUSE != 0,
                   DR_EFFECT_FRONT_SPECULAR != 0, out_.term[DR_TERM_FRONT_DIFFUSE],
                   out_.term[DR_TERM_FRONT_SPECULAR]);
#endif
#if DR_EFFECT_BACK_DIFFUSE || DR_EFFECT_BACK_SPECULAR
    vec3 back_d = vec3(0.0), back_s = vec3(0.0);
    pl_shade_point(true, radius, chord.exit_normal, -chord.inside_dir, t_view,
                   DR_EFFECT_BACK_DIFFUSE != 0, DR_EFFECT_BACK_SPECULAR != 0, back_d, back_s);
    // Seen through the liquid along the view chord.
    out_.term[DR_TERM_BACK_DIFFUSE] = back_d * beer_view;
    out_.term[DR_TERM_BACK_SPECULAR] = back_s * beer_view;
#endif
#if DR_EFFECT_ENV_REFLECTION
#if DR_EFFECT_FRESNEL
    float r_view = 1.0 - t_view;
#else
    float r_view = 1.0;
#endif
    out_.term[DR_TERM_ENV_REFLECTION] = dr_environment_lookup(reflect(dir, normal)) * r_view;
#endif
#if DR_EFFECT_ENV_REFRACTION
    out_.term[DR_TERM_ENV_REFRACTION] = dr_environment_lookup(chord.exit_dir) * out_.transmittance;
#endif
    return out_;
}

