/* sphere.h — kernels of a sphere seen by a camera: the sphere front hit
 * (docs/model.md §4; C: dr_sphere_front_t in src/trace/sphere.c) and the
 * sphere screen bound (§12; C: dr_sphere_screen_bound in
 * src/scene/sphere_bound.c); GLSL: the kernels, fed by pipeline.glsl. */
#ifndef DROPREF_KERNELS_SPHERE_H
#define DROPREF_KERNELS_SPHERE_H

#include "lang.h"

DRK_STRUCT(drk_sphere_hit)
    bool met;   /* the ray enters the sphere at t ≥ 0 from outside */
    drk_real t; /* the entering parameter; −1 when not met */
DRK_END(drk_sphere_hit)

/* **Sphere front hit**: the entering intersection of the ray origin + t·dir
 * (dir unit) with the sphere (centre, radius), met when the origin is
 * strictly outside and the line enters it at t ≥ 0 (not for a miss, a
 * sphere behind, or an origin inside or on the sphere). The formulation of
 * Ray Tracing Gems ch. 7: with f = origin − centre and b = f·dir,
 * Δ = r² − |f − b·dir|² (not b² − (|f|² − r²): no cancellation of two huge
 * squares for a far or grazing sphere) and t = c / (−b + sqrt(Δ)),
 * c = |f|² − r², so neither root comes from subtracting nearly equal
 * numbers. */
DRK_FN drk_sphere_hit drk_sphere_front_hit(drk_vec3 origin, drk_vec3 dir, drk_vec3 centre,
                                           drk_real radius)
{
    drk_sphere_hit h;
    h.met = false;
    h.t = -1.0;
    drk_vec3 f = v3_sub(origin, centre);
    drk_real b = v3_dot(f, dir);
    drk_real c = v3_dot(f, f) - radius * radius;
    /* Inside or on the sphere: it has no entering point ahead of the origin.
     * Outside and moving away (b ≥ 0): both roots are behind. */
    if (!(c > 0.0) || !(b < 0.0))
        return h;
    drk_vec3 v = v3_sub(f, v3_scale(dir, b));
    drk_real delta = radius * radius - v3_dot(v, v);
    if (!(delta >= 0.0))
        return h;
    /* b < 0, so q = −b + sqrt(Δ) > 0 is a sum of two non-negative terms;
     * the nearer root is c/q (c > 0, q > 0). */
    h.met = true;
    h.t = c / (-b + sqrt(delta));
    return h;
}

DRK_STRUCT(drk_screen_bound)
    bool bounded;           /* false: the sphere reaches the eye plane */
    drk_real axis_x, axis_y; /* unit direction of the centre's (x, y) */
    drk_real rho_min, rho_max, tau;
DRK_END(drk_screen_bound)

/* **Sphere screen bound**: the smallest rectangle of the camera's tangent
 * plane — (x/z, y/z) of the view coordinates in perspective, (x, y)
 * orthographic — holding the projection of the sphere at view coordinates
 * (x, y, z) (z along the view direction) of radius `radius`: ρ along the
 * axis in [rho_min, rho_max], |σ| ≤ tau across it. In perspective it is
 * bounded only when z > R. */
DRK_FN drk_screen_bound drk_sphere_screen_bound(drk_real x, drk_real y, drk_real z,
                                                drk_real radius, bool ortho)
{
    drk_screen_bound sb;
    drk_real h = drk_hypot(x, y);
    sb.axis_x = h > 0.0 ? x / h : 1.0;
    sb.axis_y = h > 0.0 ? y / h : 0.0;
    sb.bounded = true;
    sb.rho_min = 0.0;
    sb.rho_max = 0.0;
    sb.tau = 0.0;
    if (ortho) {
        sb.rho_min = h - radius;
        sb.rho_max = h + radius;
        sb.tau = radius;
        return sb;
    }
    drk_real g = (z - radius) * (z + radius);
    if (!(z > radius) || !(g > 0.0)) {
        sb.bounded = false;
        return sb;
    }
    drk_real m = sqrt(h * h + g);
    drk_real big = h * z + radius * m; /* > 0: a sum of non-negative terms */
    sb.rho_max = big / g;
    sb.rho_min = (h - radius) * (h + radius) / big;
    sb.tau = radius / sqrt(g);
    return sb;
}

#endif
