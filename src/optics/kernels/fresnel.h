/* fresnel.h — the kernel of docs/model.md §5: unpolarised Fresnel
 * reflectance and transmittance of a smooth dielectric interface (C:
 * dr_fresnel_unpolarized in src/optics/fresnel.c; GLSL: the kernel). */
#ifndef DROPREF_KERNELS_FRESNEL_H
#define DROPREF_KERNELS_FRESNEL_H

#include "lang.h"

DRK_STRUCT(drk_fresnel)
    drk_real rs, rp; /* s- and p-polarised reflectances */
    drk_real r;      /* (rs + rp) / 2 */
    drk_real t;      /* transmittance from the transmission amplitudes */
    drk_real ts, tp; /* s- and p-polarised transmittances, t = (ts + tp)/2 */
    drk_real cos_t;  /* cosine of the transmission angle; 0 on TIR */
    bool tir;        /* total internal reflection: r = 1, t = 0 */
DRK_END(drk_fresnel)

/* **Unpolarised Fresnel**: cos_i ∈ [0, 1], n > 0; from_inside: the ray
 * arrives from inside the liquid. */
DRK_FN drk_fresnel drk_fresnel_unpolarized(drk_real n, drk_real cos_i, bool from_inside)
{
    /* n1: index on the incident side, n2: the other side. */
    drk_real n1 = from_inside ? n : 1.0;
    drk_real n2 = from_inside ? 1.0 : n;
    drk_fresnel f;
    /* cos² θt = 1 − r² sin² θi = (1 − r)(1 + r) + r² cos² θi, r = n1/n2:
     * the first form is exact near normal incidence, the second keeps
     * grazing incidence accurate as n → 1. */
    drk_real r = n1 / n2;
    drk_real cos2_t = cos_i * cos_i > 0.5 ? 1.0 - r * r * (1.0 - cos_i) * (1.0 + cos_i)
                                          : (1.0 - r) * (1.0 + r) + r * r * cos_i * cos_i;
    if (cos2_t <= 0.0) {
        /* Past the critical angle; from outside only at exact grazing
         * incidence with n = 1, which reflects everything but is no TIR. */
        f.rs = 1.0;
        f.rp = 1.0;
        f.r = 1.0;
        f.t = 0.0;
        f.ts = 0.0;
        f.tp = 0.0;
        f.cos_t = 0.0;
        f.tir = from_inside;
        return f;
    }
    drk_real cos_t = sqrt(cos2_t);
    drk_real a = n1 * cos_i, b = n2 * cos_t; /* s terms */
    drk_real c = n2 * cos_i, d = n1 * cos_t; /* p terms */
    drk_real rs = (a - b) / (a + b);
    drk_real rp = (c - d) / (c + d);
    f.rs = rs * rs;
    f.rp = rp * rp;
    f.r = 0.5 * (f.rs + f.rp);
    /* T from the transmission amplitudes, t² · (n2 cos θt)/(n1 cos θi):
     * accurate where R → 1, and makes R + T = 1 a check rather than a
     * definition. cos θt > 0 here and n1, n2 ≥ 1 on the domain, so neither
     * denominator is zero (at cos_i = 0 this gives R = 1, T = 0). */
    drk_real prod = 4.0 * n1 * cos_i * n2 * cos_t;
    f.ts = prod / ((a + b) * (a + b));
    f.tp = prod / ((c + d) * (c + d));
    f.t = 0.5 * (f.ts + f.tp);
    f.cos_t = cos_t;
    f.tir = false;
    return f;
}

#endif
