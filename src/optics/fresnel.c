/* fresnel.c — model.md §5.4: unpolarised Fresnel reflectance and
 * transmittance of a smooth dielectric interface. */
#include <math.h>

#include "dropref/dr_optics.h"
#include "vec3.h"

dr_fresnel dr_fresnel_unpolarized(double n, double cos_i, dr_side side)
{
    /* n1: index on the incident side, n2: the other side. */
    double n1 = side == DR_FROM_INSIDE ? n : 1.0;
    double n2 = side == DR_FROM_INSIDE ? 1.0 : n;
    dr_fresnel f;
    double sin_i = sqrt_one_minus_sq(cos_i);
    double sin_t = n1 / n2 * sin_i;
    if (sin_t >= 1.0) {
        f.rs = f.rp = f.r = 1.0;
        f.t = 0.0;
        f.cos_t = 0.0;
        f.tir = 1;
        return f;
    }
    double cos_t = sqrt_one_minus_sq(sin_t);
    double a = n1 * cos_i, b = n2 * cos_t; /* s terms */
    double c = n2 * cos_i, d = n1 * cos_t; /* p terms */
    double rs = (a - b) / (a + b);
    double rp = (c - d) / (c + d);
    f.rs = rs * rs;
    f.rp = rp * rp;
    f.r = 0.5 * (f.rs + f.rp);
    /* T from the transmission amplitudes, t² · (n2 cos θt)/(n1 cos θi):
     * accurate where R → 1, and makes R + T = 1 a check rather than a
     * definition. At cos_i = 0 both are 0/0: grazing light is reflected. */
    if (a + b == 0.0 || c + d == 0.0) {
        f.rs = f.rp = f.r = 1.0;
        f.t = 0.0;
    } else {
        double prod = 4.0 * n1 * cos_i * n2 * cos_t;
        double ts = prod / ((a + b) * (a + b));
        double tp = prod / ((c + d) * (c + d));
        f.t = 0.5 * (ts + tp);
    }
    f.cos_t = cos_t;
    f.tir = 0;
    return f;
}
