/* droplet_layer.c — docs/model.md §8 "droplet layer". Every formula comes
 * from src/optics; this file only decides which terms run and how they are
 * weighted. */
#include "droplet_layer.h"

#include <string.h>

#include "dropref/dr_optics.h"
#include "render_rgb.h"

static dr_vec3 neg(dr_vec3 a)
{
    dr_vec3 r = {-a.x, -a.y, -a.z};
    return r;
}

static double dot(dr_vec3 a, dr_vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }

static int on(const droplet_model *m, uint32_t effect) { return (m->effects & effect) != 0; }

/* Transmittance from outside at cosine c, or 1 with Fresnel off. */
static double transmit(const droplet_model *m, double c)
{
    if (!on(m, DR_EFFECT_FRESNEL))
        return 1.0;
    return dr_fresnel_unpolarized(m->liquid->n, c, DR_FROM_OUTSIDE).t;
}

/* Table 1, or all ones with Fresnel off (model.md §8). */
static dr_factors factors(const droplet_model *m, dr_surface s, dr_arrival a,
                          double t_view, double t_light)
{
    if (!on(m, DR_EFFECT_FRESNEL)) {
        dr_factors one = {1.0, 1.0};
        return one;
    }
    return dr_table1(s, a, t_view, t_light);
}

/* Diffuse and specular radiance at one point (outer normal `normal`, unit
 * direction to the viewer `to_viewer`), direct or through every refracted
 * path. want_d / want_s say which of the two terms are on. */
static void shade_point(const droplet_model *m, dr_surface surface, double radius,
                        dr_vec3 normal, dr_vec3 to_viewer, double t_view,
                        int want_d, int want_s, dr_rgb *diffuse, dr_rgb *specular)
{
    const dr_liquid *liq = m->liquid;
    dr_rgb kd = rgb_mul(liq->diffuse, m->light_rgb);
    dr_rgb ks = rgb_scale(m->light_rgb, liq->specular_weight);
    double lm = dot(m->light_dir, normal);
    if (lm < 0.0) {
        dr_vec3 to_light = neg(m->light_dir);
        dr_factors f = factors(m, surface, DR_ARRIVAL_DIRECT, t_view, transmit(m, -lm));
        if (want_d)
            *diffuse = rgb_add(*diffuse, rgb_scale(kd, dr_diffuse_lobe(normal, to_light) * f.diffuse));
        if (want_s)
            *specular = rgb_add(*specular, rgb_scale(ks, dr_specular_lobe(normal, to_light, to_viewer,
                                                                        liq->roughness) * f.specular));
        return;
    }
    if (!on(m, DR_EFFECT_LIGHT_REFRACTION))
        return;
    dr_entry_result paths = dr_entry_solve(liq->n, m->light_dir, normal, m->entry_iterations);
    for (int i = 0; i < paths.count; i++) {
        const dr_entry_path *p = &paths.paths[i];
        dr_factors f = factors(m, surface, DR_ARRIVAL_REFRACTED, t_view, p->transmission);
        dr_rgb beer = on(m, DR_EFFECT_ABSORPTION) ? rgb_beer(liq->absorption, radius * p->length)
                                                  : rgb_all(1.0);
        dr_vec3 to_light = neg(p->chord_dir);
        if (want_d)
            *diffuse = rgb_add(*diffuse, rgb_scale(rgb_mul(kd, beer),
                                                   dr_diffuse_lobe(normal, to_light) * f.diffuse));
        if (want_s)
            *specular = rgb_add(*specular,
                                rgb_scale(rgb_mul(ks, beer),
                                          dr_specular_lobe(normal, to_light, to_viewer, liq->roughness) *
                                              f.specular));
    }
}

static dr_vec3 reflect(dr_vec3 d, dr_vec3 n)
{
    double k = 2.0 * dot(d, n);
    dr_vec3 r = {d.x - k * n.x, d.y - k * n.y, d.z - k * n.z};
    return r;
}

void dr_droplet_layer(const droplet_model *m, double radius, dr_vec3 normal,
                      dr_vec3 view_dir, droplet_shading *out)
{
    memset(out, 0, sizeof *out);
    const dr_liquid *liq = m->liquid;
    dr_view_chord chord = dr_view_refract(liq->n, view_dir, normal);
    double t_view = transmit(m, chord.cos_i);
    dr_rgb beer_view = on(m, DR_EFFECT_ABSORPTION) ? rgb_beer(liq->absorption, radius * chord.chord)
                                                   : rgb_all(1.0);
    /* τ: in through the front, out through the back at the same angle. */
    out->transmittance = rgb_scale(beer_view, t_view * t_view);

    int fd = on(m, DR_EFFECT_FRONT_DIFFUSE), fs = on(m, DR_EFFECT_FRONT_SPECULAR);
    if (fd || fs)
        shade_point(m, DR_SURFACE_FRONT, radius, normal, neg(view_dir), t_view, fd, fs,
                    &out->term[DR_TERM_FRONT_DIFFUSE], &out->term[DR_TERM_FRONT_SPECULAR]);

    int bd = on(m, DR_EFFECT_BACK_DIFFUSE), bs = on(m, DR_EFFECT_BACK_SPECULAR);
    if (bd || bs) {
        shade_point(m, DR_SURFACE_BACK, radius, chord.exit_normal, neg(chord.inside_dir), t_view,
                    bd, bs, &out->term[DR_TERM_BACK_DIFFUSE], &out->term[DR_TERM_BACK_SPECULAR]);
        /* Seen through the liquid along the view chord. */
        out->term[DR_TERM_BACK_DIFFUSE] = rgb_mul(out->term[DR_TERM_BACK_DIFFUSE], beer_view);
        out->term[DR_TERM_BACK_SPECULAR] = rgb_mul(out->term[DR_TERM_BACK_SPECULAR], beer_view);
    }

    if (on(m, DR_EFFECT_ENV_REFLECTION)) {
        double r_view = on(m, DR_EFFECT_FRESNEL) ? 1.0 - t_view : 1.0;
        out->term[DR_TERM_ENV_REFLECTION] =
            rgb_scale(dr_environment_lookup(m->env, reflect(view_dir, normal)), r_view);
    }
    if (on(m, DR_EFFECT_ENV_REFRACTION))
        out->term[DR_TERM_ENV_REFRACTION] =
            rgb_mul(dr_environment_lookup(m->env, chord.exit_dir), out->transmittance);
}
