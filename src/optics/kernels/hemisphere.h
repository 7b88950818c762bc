/* hemisphere.h — kernels of docs/model.md §3: the hemisphere
 * parametrisation of a tessellated quad, its inverse, the visible cap
 * parametrisation and the hemisphere frame (C: src/optics/hemisphere.c;
 * GLSL: the kernels). */
#ifndef DROPREF_KERNELS_HEMISPHERE_H
#define DROPREF_KERNELS_HEMISPHERE_H

#include "lang.h"

/* **Hemisphere parametrisation**: (u, v) ∈ [0,1]² → offset from the centre
 * in the hemisphere frame (z along the pole); |offset| = radius, z ≥ 0. */
DRK_FN drk_vec3 drk_hemisphere_offset(drk_real u, drk_real v, drk_real radius)
{
    drk_real up = 2.0 * u - 1.0, vp = 2.0 * v - 1.0;
    drk_real au = drk_abs(up), av = drk_abs(vp);
    drk_real r = au > av ? au : av; /* concentric squares → circles */
    drk_real len = drk_hypot(up, vp);
    if (len == 0.0)
        return v3(0.0, 0.0, radius); /* the pole */
    drk_real k = radius * r / len;
    /* z = R sqrt(1 − r²), written (1 − r)(1 + r) to keep the rim accurate. */
    return v3(k * up, k * vp, radius * sqrt_one_minus_sq(r));
}

/* **Visible cap parametrisation**: the point where the ray from an eye on
 * the pole axis at distance radius/q through the disk point of (u, v) meets
 * the sphere; q = 0 is the hemisphere parametrisation, bit for bit. */
DRK_FN drk_vec3 drk_cap_offset(drk_real u, drk_real v, drk_real radius, drk_real q)
{
    drk_real up = 2.0 * u - 1.0, vp = 2.0 * v - 1.0;
    drk_real au = drk_abs(up), av = drk_abs(vp);
    drk_real r = au > av ? au : av;
    drk_real len = drk_hypot(up, vp);
    if (len == 0.0)
        return v3(0.0, 0.0, radius); /* the pole */
    /* w = cos of the hemisphere's polar angle at r; the eye's ray through
     * the disk point r·tan(asin q) meets the sphere where the polar angle θ
     * has cos θ = (q + w)/(1 + q w), sin θ = r sqrt(1 − q²)/(1 + q w). */
    drk_real w = sqrt_one_minus_sq(r);
    drk_real den = 1.0 + q * w;
    drk_real k = radius * r * sqrt_one_minus_sq(q) / (den * len);
    return v3(k * up, k * vp, radius * (q + w) / den);
}

DRK_STRUCT(drk_uv)
    drk_real u, v;
DRK_END(drk_uv)

/* The inverse of the hemisphere parametrisation: an offset with z ≥ 0 on
 * the sphere of the given radius → (u, v); (0.5, 0.5) at the pole. */
DRK_FN drk_uv drk_hemisphere_uv(drk_vec3 offset, drk_real radius)
{
    drk_uv uv;
    uv.u = 0.5;
    uv.v = 0.5;
    drk_real rho = drk_hypot(offset.x, offset.y);
    if (rho == 0.0)
        return uv;
    /* r = sin(polar angle): from the (x, y) radius near the pole, from z near
     * the rim, whichever is better conditioned. */
    drk_real r = rho / radius;
    if (r > 0.7071067811865476)
        r = sqrt_one_minus_sq(offset.z / radius);
    if (r > 1.0)
        r = 1.0;
    drk_real cx = offset.x / rho, cy = offset.y / rho;
    drk_real m = drk_abs(cx) > drk_abs(cy) ? drk_abs(cx) : drk_abs(cy);
    uv.u = 0.5 * (r * cx / m + 1.0);
    uv.v = 0.5 * (r * cy / m + 1.0);
    return uv;
}

DRK_STRUCT(drk_frame)
    drk_vec3 tx, ty; /* with the pole, a right-handed orthonormal basis */
DRK_END(drk_frame)

/* **Hemisphere frame** of the unit `pole`: Duff et al. 2017, "Building an
 * Orthonormal Basis, Revisited" — branchless apart from the sign,
 * continuous everywhere except across z = 0. */
DRK_FN drk_frame drk_hemisphere_frame(drk_vec3 pole)
{
    drk_frame f;
    drk_real s = drk_sign_one(pole.z); /* the sign of pole.z, −0 included */
    drk_real a = -1.0 / (s + pole.z);
    drk_real b = pole.x * pole.y * a;
    f.tx = v3(1.0 + s * pole.x * pole.x * a, s * b, -s * pole.x);
    f.ty = v3(b, s + pole.y * pole.y * a, -pole.y);
    return f;
}

#endif
