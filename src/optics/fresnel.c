/* fresnel.c — model.md §5: unpolarised Fresnel reflectance and
 * transmittance of a smooth dielectric interface. */
#include <math.h>

#include "dropref/dr_optics.h"

dr_fresnel dr_fresnel_unpolarized(double n, double cos_i, dr_side side)
{
    /* n1: index on the incident side, n2: the other side. */
    double n1 = side == DR_FROM_INSIDE ? n : 1.0;
    double n2 = side == DR_FROM_INSIDE ? 1.0 : n;
    dr_fresnel f;
    /* cos² θt = 1 − r² sin² θi = (1 − r)(1 + r) + r² cos² θi, r = n1/n2:
     * the first form is exact near normal incidence, the second keeps
     * grazing incidence accurate as n → 1. */
    double r = n1 / n2;
    double cos2_t = cos_i * cos_i > 0.5 ? 1.0 - r * r * (1.0 - cos_i) * (1.0 + cos_i)
                                        : (1.0 - r) * (1.0 + r) + r * r * cos_i * cos_i;
    if (cos2_t <= 0.0) {
        /* Past the critical angle; from outside only at exact grazing
         * incidence with n = 1, which reflects everything but is no TIR. */
        f.rs = f.rp = f.r = 1.0;
        f.t = f.ts = f.tp = 0.0;
        f.cos_t = 0.0;
        f.tir = side == DR_FROM_INSIDE;
        return f;
    }
    double cos_t = sqrt(cos2_t);
    double a = n1 * cos_i, b = n2 * cos_t; /* s terms */
    double c = n2 * cos_i, d = n1 * cos_t; /* p terms */
    double rs = (a - b) / (a + b);
    double rp = (c - d) / (c + d);
    f.rs = rs * rs;
    f.rp = rp * rp;
    f.r = 0.5 * (f.rs + f.rp);
    /* T from the transmission amplitudes, t² · (n2 cos θt)/(n1 cos θi):
     * accurate where R → 1, and makes R + T = 1 a check rather than a
     * definition. cos θt > 0 here, so neither denominator is zero. */
    double prod = 4.0 * n1 * cos_i * n2 * cos_t;
    double ts = prod / ((a + b) * (a + b));
    double tp = prod / ((c + d) * (c + d));
    f.ts = ts;
    f.tp = tp;
    f.t = 0.5 * (ts + tp);
    f.cos_t = cos_t;
    f.tir = 0;
    return f;
}

dr_fresnel dr_fresnel_sp(double n, double cos_i, dr_side side)
{
    return dr_fresnel_unpolarized(n, cos_i, side);
}
