/* refraction.h — kernels of docs/model.md §4: Snell refraction and the view
 * chord (C: src/optics/refraction.c; GLSL: the kernels themselves, and
 * dr_view_refract in optics.glsl). */
#ifndef DROPREF_KERNELS_REFRACTION_H
#define DROPREF_KERNELS_REFRACTION_H

#include "lang.h"

/* **Snell refraction** when both cosines are known: T = η D + (η cos θi −
 * cos θt) N, N facing the incident side. The one place a refracted
 * direction is formed. */
DRK_FN drk_vec3 drk_snell_direction(drk_vec3 dir, drk_vec3 normal, drk_real eta, drk_real cos_i,
                                    drk_real cos_t)
{
    return v3_combine(dir, eta, normal, eta * cos_i - cos_t);
}

DRK_STRUCT(drk_refraction)
    bool refracted; /* false: total internal reflection */
    drk_vec3 dir;   /* the refracted direction; 0 on TIR */
DRK_END(drk_refraction)

/* **Snell refraction** of the unit `dir` at a surface whose unit `normal`
 * faces the incident side; eta = n_incident / n_transmitted. */
DRK_FN drk_refraction drk_refract(drk_vec3 dir, drk_vec3 normal, drk_real eta)
{
    drk_refraction r;
    drk_real cos_i = -v3_dot(dir, normal);
    drk_real sin2_t = eta * eta * (1.0 - cos_i) * (1.0 + cos_i);
    r.refracted = !(sin2_t > 1.0);
    r.dir = v3(0.0, 0.0, 0.0);
    if (r.refracted)
        r.dir = drk_snell_direction(dir, normal, eta, cos_i, sqrt(1.0 - sin2_t));
    return r;
}

DRK_STRUCT(drk_view_chord)
    drk_real cos_i;       /* incidence cosine at the front point */
    drk_real cos_t;       /* refraction cosine */
    drk_real chord;       /* |P_b − P_f| on the unit sphere, 2 cos θt */
    drk_vec3 inside_dir;  /* refracted direction inside */
    drk_vec3 exit_normal; /* outer normal at the back point P_b */
    drk_vec3 exit_dir;    /* direction after leaving through P_b: set by the caller */
DRK_END(drk_view_chord)

/* **View chord** through the unit sphere (dot(dir, normal) ≤ 0), up to the
 * exit direction E = n T − (n cos θt − cos θi) n_b. E is each side's own:
 * the C oracle re-measures both angles at P_b (cos_in = (T, n_b), cos_out
 * by Snell), equal to the entry angles up to its rounding; in float,
 * sqrt(1 − n² sin² θ) near grazing would cost 1e-4, so GLSL uses the entry
 * cosines as the formula states. The chord never totally reflects at P_b. */
DRK_FN drk_view_chord drk_view_chord_enter(drk_real n, drk_vec3 dir, drk_vec3 normal)
{
    drk_view_chord c;
    c.cos_i = -v3_dot(dir, normal);
    if (c.cos_i < 0.0)
        c.cos_i = 0.0; /* defensive: a back-facing hit is treated as grazing */
    if (c.cos_i > 1.0)
        c.cos_i = 1.0;
    drk_real sin_i = sqrt_one_minus_sq(c.cos_i);
    drk_real sin_t = sin_i / n;
    c.cos_t = sqrt_one_minus_sq(sin_t);
    /* Entering the liquid: η = 1/n; never TIR from the less dense side. */
    drk_real eta = 1.0 / n;
    c.inside_dir = drk_snell_direction(dir, normal, eta, c.cos_i, c.cos_t);
    c.chord = 2.0 * c.cos_t;
    /* P_b = P_f + chord·T on the unit sphere, so the back normal is
     * n_b = n_f + 2 cos θt · T; renormalised to absorb rounding. */
    c.exit_normal = v3_normalize(v3_combine(normal, 1.0, c.inside_dir, c.chord));
    c.exit_dir = v3(0.0, 0.0, 0.0);
    return c;
}

#endif
