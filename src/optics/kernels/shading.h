/* shading.h — kernels of docs/model.md §7: Table 1, the diffuse and
 * specular lobes, Bouguer–Beer attenuation (C: src/optics/shading.c;
 * GLSL: the kernels, and dr_beer per channel in optics.glsl). */
#ifndef DROPREF_KERNELS_SHADING_H
#define DROPREF_KERNELS_SHADING_H

#include "lang.h"

DRK_STRUCT(drk_factors)
    drk_real diffuse, specular;
DRK_END(drk_factors)

/* **Table 1**: back — the back surface (else the front); refracted — the
 * light arrives along a refracted path (else directly); t_view = T of the
 * view ray; t_light = T_f or T_b (direct) or T_p (refracted). */
DRK_FN drk_factors drk_table1(bool back, bool refracted, drk_real t_view, drk_real t_light)
{
    drk_factors f;
    if (!back) {
        if (!refracted) {
            f.diffuse = 1.0;
            f.specular = 1.0 - t_light;
        } else {
            f.diffuse = t_light;
            f.specular = t_view * t_light;
        }
    } else {
        if (!refracted) {
            f.diffuse = t_view;
            f.specular = t_light * t_view;
        } else {
            f.diffuse = t_light * t_view;
            f.specular = t_light * (1.0 - t_light) * t_view;
        }
    }
    return f;
}

/* **Diffuse lobe** (Lambert): |(N, l)| / π, l toward where the light comes
 * from. */
DRK_FN drk_real drk_diffuse_lobe(drk_vec3 normal, drk_vec3 to_light)
{
    return drk_abs(v3_dot(normal, to_light)) / DR_PI;
}

/* **Specular lobe**: Cook–Torrance without its Fresnel term,
 * D G / (4 (N,l)(N,v)) · (N,l), Beckmann D (RMS slope `roughness`),
 * V-cavity G; 0 for a grazing or back-facing configuration. */
DRK_FN drk_real drk_specular_lobe(drk_vec3 normal, drk_vec3 to_light, drk_vec3 to_viewer,
                                  drk_real roughness)
{
    /* N on the light's side; the viewer mirrored onto that side when the
     * lobe is seen through the surface (model.md §7 "specular lobe"). */
    drk_real nl = v3_dot(normal, to_light);
    if (nl < 0.0) {
        normal = v3_scale(normal, -1.0);
        nl = -nl;
    }
    drk_real nv = v3_dot(normal, to_viewer);
    if (nv < 0.0) {
        to_viewer = v3_combine(to_viewer, 1.0, normal, -2.0 * nv);
        nv = -nv;
    }
    if (nl <= 0.0 || nv <= 0.0)
        return 0.0;
    drk_vec3 h = v3_add(to_light, to_viewer);
    drk_real hl = v3_length(h);
    if (hl == 0.0)
        return 0.0; /* defensive: l = −v cannot happen with both on one side */
    h = v3_scale(h, 1.0 / hl);
    drk_real nh = v3_dot(normal, h);
    drk_real vh = v3_dot(to_viewer, h);
    if (nh <= 0.0 || vh <= 0.0)
        return 0.0;
    /* Beckmann: D = exp(−tan² θh / m²) / (π m² cos⁴ θh). */
    drk_real m2 = roughness * roughness;
    drk_real nh2 = nh * nh;
    drk_real tan2 = (1.0 - nh2) / nh2;
    drk_real d = exp(-tan2 / m2) / (DR_PI * m2 * nh2 * nh2);
    /* V-cavity masking–shadowing (Cook & Torrance 1982). */
    drk_real g = drk_min(1.0, drk_min(2.0 * nh * nv / vh, 2.0 * nh * nl / vh));
    /* D G / (4 (N·l)(N·v)) · (N·l) */
    return d * g / (4.0 * nv);
}

/* **Bouguer–Beer**: exp(−χ l). */
DRK_FN drk_real drk_beer(drk_real chi, drk_real path_length)
{
    return exp(-chi * path_length);
}

#endif
