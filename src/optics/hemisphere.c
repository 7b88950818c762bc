/* hemisphere.c — model.md §3: the hemisphere parametrisation of a
 * tessellated quad, its inverse, the visible cap parametrisation (the same
 * quad mapped onto the part of the sphere an eye at a finite distance
 * sees), and the hemisphere frame. */
#include <math.h>

#include "dropref/dr_optics.h"
#include "vec3.h"

dr_vec3 dr_hemisphere_offset(double u, double v, double radius)
{
    double up = 2.0 * u - 1.0, vp = 2.0 * v - 1.0;
    double au = fabs(up), av = fabs(vp);
    double r = au > av ? au : av;   /* concentric squares → circles */
    double len = hypot(up, vp);
    if (len == 0.0)
        return v3(0.0, 0.0, radius); /* the pole */
    double k = radius * r / len;
    /* z = R sqrt(1 − r²), written (1 − r)(1 + r) to keep the rim accurate. */
    return v3(k * up, k * vp, radius * sqrt_one_minus_sq(r));
}

dr_vec3 dr_cap_offset(double u, double v, double radius, double q)
{
    double up = 2.0 * u - 1.0, vp = 2.0 * v - 1.0;
    double au = fabs(up), av = fabs(vp);
    double r = au > av ? au : av;
    double len = hypot(up, vp);
    if (len == 0.0)
        return v3(0.0, 0.0, radius); /* the pole */
    /* w = cos of the hemisphere's polar angle at r; the eye's ray through
     * the disk point r·tan(asin q) meets the sphere where the polar angle θ
     * has cos θ = (q + w)/(1 + q w), sin θ = r sqrt(1 − q²)/(1 + q w). At
     * q = 0 these are the hemisphere's own values, bit for bit. */
    double w = sqrt_one_minus_sq(r);
    double den = 1.0 + q * w;
    double k = radius * r * sqrt_one_minus_sq(q) / (den * len);
    return v3(k * up, k * vp, radius * (q + w) / den);
}

void dr_hemisphere_uv(dr_vec3 offset, double radius, double *u, double *v)
{
    double rho = hypot(offset.x, offset.y);
    if (rho == 0.0) {
        *u = 0.5;
        *v = 0.5;
        return;
    }
    /* r = sin(polar angle): from the (x, y) radius near the pole, from z near
     * the rim, whichever is better conditioned. */
    double r = rho / radius;
    if (r > 0.7071067811865476)
        r = sqrt_one_minus_sq(offset.z / radius);
    if (r > 1.0)
        r = 1.0;
    double cx = offset.x / rho, cy = offset.y / rho;
    double m = fabs(cx) > fabs(cy) ? fabs(cx) : fabs(cy);
    *u = 0.5 * (r * cx / m + 1.0);
    *v = 0.5 * (r * cy / m + 1.0);
}

void dr_hemisphere_frame(dr_vec3 pole, dr_vec3 *tx, dr_vec3 *ty)
{
    /* Duff et al. 2017, "Building an Orthonormal Basis, Revisited": branchless
     * apart from the sign, continuous everywhere except across z = 0. */
    double sign = copysign(1.0, pole.z);
    double a = -1.0 / (sign + pole.z);
    double b = pole.x * pole.y * a;
    *tx = v3(1.0 + sign * pole.x * pole.x * a, sign * b, -sign * pole.x);
    *ty = v3(b, sign + pole.y * pole.y * a, -pole.y);
}
