/* trace_ref.h — brute-force references for the trace tests.
 *
 * Shares no code with src/trace: every ray–sphere solve here is the textbook
 * quadratic a t² + 2 b t + c = 0 evaluated in __float128 (113-bit mantissa),
 * with a = |d|² taken as it is (the double "unit" direction is not exactly
 * unit); a long double pass only prunes droplets that are clearly missed.
 * Triangles use Möller–Trumbore in long double.
 */
#ifndef DROPREF_TESTS_TRACE_REF_H
#define DROPREF_TESTS_TRACE_REF_H

#include <float.h>
#include <math.h>
#include "quad_ref.h"
#include <stdlib.h>

#include "dropref/dr_trace.h"

typedef __float128 ref_q;

typedef struct ref_hit {
    ref_q t;
    ref_q delta;   /* reduced discriminant b² − a c, for conditioning */
    uint32_t index;
} ref_hit;

/* Clearly missed in long double: the (generous) margin keeps every sphere the
 * exact solve could hit. */
static inline int ref_clearly_missed(const dr_ray *ray, const dr_droplet *d)
{
    long double fx = (long double)ray->origin.x - d->center.x;
    long double fy = (long double)ray->origin.y - d->center.y;
    long double fz = (long double)ray->origin.z - d->center.z;
    long double a = (long double)ray->dir.x * ray->dir.x +
                    (long double)ray->dir.y * ray->dir.y +
                    (long double)ray->dir.z * ray->dir.z;
    long double b = fx * ray->dir.x + fy * ray->dir.y + fz * ray->dir.z;
    long double ff = fx * fx + fy * fy + fz * fz;
    long double r2 = (long double)d->radius * d->radius;
    long double c = ff - r2;
    long double disc = b * b - a * c;
    return disc < -1e-12L * (b * b + fabsl(a * c) + r2);
}

/* The front (entering) hit of one sphere in [tmin, tmax], exactly enough:
 * returns 1 and fills *hit. Origin inside or on the sphere: 0. */
static inline int ref_front_hit(const dr_ray *ray, const dr_droplet *d,
                                uint32_t index, ref_hit *hit)
{
    ref_q fx = (ref_q)ray->origin.x - (ref_q)d->center.x;
    ref_q fy = (ref_q)ray->origin.y - (ref_q)d->center.y;
    ref_q fz = (ref_q)ray->origin.z - (ref_q)d->center.z;
    ref_q dx = ray->dir.x, dy = ray->dir.y, dz = ray->dir.z;
    ref_q a = dx * dx + dy * dy + dz * dz;
    ref_q b = fx * dx + fy * dy + fz * dz;
    ref_q r = d->radius;
    ref_q c = fx * fx + fy * fy + fz * fz - r * r;
    if (c <= 0)
        return 0;
    ref_q disc = b * b - a * c;
    if (disc < 0 || b >= 0)
        return 0;
    ref_q t = (-b - sqrtq(disc)) / a;
    if (t < (ref_q)ray->tmin || t > (ref_q)ray->tmax)
        return 0;
    hit->t = t;
    hit->delta = disc / a;
    hit->index = index;
    return 1;
}

static inline int ref_hit_before(const ref_hit *a, const ref_hit *b)
{
    return a->t < b->t || (a->t == b->t && a->index < b->index);
}

/* All front hits, sorted by (t, index): returns how many (≤ cap). The first
 * `cap` of the sorted list are kept. */
static inline int ref_all_hits(const dr_ray *ray, const dr_droplet *drops,
                               size_t count, ref_hit *out, int cap)
{
    int n = 0;
    for (size_t i = 0; i < count; i++) {
        ref_hit h;
        if (ref_clearly_missed(ray, &drops[i]) ||
            !ref_front_hit(ray, &drops[i], (uint32_t)i, &h))
            continue;
        int j = n < cap ? n : cap - 1;
        if (n >= cap && !ref_hit_before(&h, &out[cap - 1]))
            continue;
        while (j > 0 && ref_hit_before(&h, &out[j - 1])) {
            out[j] = out[j - 1];
            j--;
        }
        out[j] = h;
        if (n < cap)
            n++;
    }
    return n;
}

/* The exact hit point o + t·d in __float128, and | |p − c| − r | of a double
 * point p. */
static inline ref_q ref_sphere_distance(dr_vec3 p, const dr_droplet *d)
{
    ref_q x = (ref_q)p.x - d->center.x, y = (ref_q)p.y - d->center.y,
          z = (ref_q)p.z - d->center.z;
    return fabsq(sqrtq(x * x + y * y + z * z) - (ref_q)d->radius);
}

/* Angle-free normal error: |n − (p_exact − c)/r| with p_exact = o + t_ref d. */
static inline double ref_normal_error(const dr_ray *ray, const ref_hit *h,
                                      const dr_droplet *d, dr_vec3 n)
{
    ref_q px = (ref_q)ray->origin.x + h->t * ray->dir.x - d->center.x;
    ref_q py = (ref_q)ray->origin.y + h->t * ray->dir.y - d->center.y;
    ref_q pz = (ref_q)ray->origin.z + h->t * ray->dir.z - d->center.z;
    ref_q len = sqrtq(px * px + py * py + pz * pz);
    ref_q ex = n.x - px / len, ey = n.y - py / len, ez = n.z - pz / len;
    return (double)sqrtq(ex * ex + ey * ey + ez * ez);
}

static inline dr_vec3 ref_normalize(dr_vec3 v)
{
    double len = sqrt(v.x * v.x + v.y * v.y + v.z * v.z);
    dr_vec3 out = {v.x / len, v.y / len, v.z / len};
    return out;
}

static inline dr_vec3 ref_random_unit(th_rng *rng)
{
    for (;;) {
        dr_vec3 v = {2.0 * th_uniform(rng) - 1.0, 2.0 * th_uniform(rng) - 1.0,
                     2.0 * th_uniform(rng) - 1.0};
        double l2 = v.x * v.x + v.y * v.y + v.z * v.z;
        if (l2 > 1e-4 && l2 <= 1.0)
            return ref_normalize(v);
    }
}

/* A ray from `origin` toward a point of droplet d's disc seen from origin,
 * at fraction `impact` of the radius off the centre line (1 = tangent). */
static inline dr_ray ref_aimed_ray(dr_vec3 origin, const dr_droplet *d,
                                   double impact, th_rng *rng)
{
    dr_vec3 axis = ref_normalize((dr_vec3){d->center.x - origin.x,
                                           d->center.y - origin.y,
                                           d->center.z - origin.z});
    dr_vec3 any = ref_random_unit(rng);
    /* side ⟂ axis */
    double k = any.x * axis.x + any.y * axis.y + any.z * axis.z;
    dr_vec3 side = ref_normalize((dr_vec3){any.x - k * axis.x, any.y - k * axis.y,
                                           any.z - k * axis.z});
    dr_vec3 target = {d->center.x + impact * d->radius * side.x,
                      d->center.y + impact * d->radius * side.y,
                      d->center.z + impact * d->radius * side.z};
    dr_ray ray;
    ray.origin = origin;
    ray.dir = ref_normalize((dr_vec3){target.x - origin.x, target.y - origin.y,
                                      target.z - origin.z});
    ray.tmin = 0.0;
    ray.tmax = INFINITY;
    return ray;
}

#endif
