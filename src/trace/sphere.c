/* sphere.c — robust ray–sphere intersection in double precision.
 *
 * The front hit is the kernel of src/optics/kernels/sphere.h (Ray Tracing
 * Gems ch. 7, "Precision Improvements for Ray/Sphere Intersection"). The
 * hit point is then re-projected onto the sphere (pbrt-v4): o + t·d carries
 * the rounding of t times |d| and of the origin; c + r·(p − c)/|p − c| lies
 * on the sphere to the rounding of the final sum.
 */
#include "sphere.h"

#include "dropref/dr_trace.h"
#include "../optics/kernels/sphere.h"

#include <math.h>

static double dot3(dr_vec3 a, dr_vec3 b)
{
    return a.x * b.x + a.y * b.y + a.z * b.z;
}

int dr_sphere_front_t(dr_vec3 origin, dr_vec3 dir, dr_vec3 centre,
                      double radius, double *t)
{
    drk_sphere_hit h = drk_sphere_front_hit(origin, dir, centre, radius);
    if (h.met)
        *t = h.t;
    return h.met;
}

void dr_sphere_project(dr_vec3 origin, dr_vec3 dir, double t, dr_vec3 centre,
                       double radius, dr_vec3 *point, dr_vec3 *normal)
{
    dr_vec3 w = {origin.x + t * dir.x - centre.x, origin.y + t * dir.y - centre.y,
                 origin.z + t * dir.z - centre.z};
    double len = sqrt(dot3(w, w));
    dr_vec3 n = {w.x / len, w.y / len, w.z / len};
    *normal = n;
    point->x = centre.x + radius * n.x;
    point->y = centre.y + radius * n.y;
    point->z = centre.z + radius * n.z;
}

dr_sphere_exit dr_droplet_exit(const dr_droplet *d, dr_vec3 normal, dr_vec3 dir)
{
    /* From a point on the sphere the two roots are 0 and −2R (n, d): the
     * chord is the far root itself, with no subtraction of close numbers.
     * n' = n − 2 (n, d) d has |n'|² = 1 − 4(n, d)² + 4(n, d)² = 1. */
    double nd = dot3(normal, dir);
    dr_sphere_exit e;
    e.t = -2.0 * d->radius * nd;
    e.normal.x = normal.x - 2.0 * nd * dir.x;
    e.normal.y = normal.y - 2.0 * nd * dir.y;
    e.normal.z = normal.z - 2.0 * nd * dir.z;
    e.point.x = d->center.x + d->radius * e.normal.x;
    e.point.y = d->center.y + d->radius * e.normal.y;
    e.point.z = d->center.z + d->radius * e.normal.z;
    return e;
}
