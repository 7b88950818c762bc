/* connection_light.c — docs/model.md §13 "exact sun connection": the
 * sunlight one droplet reflects or refracts onto an opaque point, the
 * external reflection and every path of orders 0 … K − 1 found by the
 * external connection of src/optics, each with its
 * Fresnel product, its Beer factor and its path density, and each checked
 * for occluders on its two outside segments. */
#include <math.h>
#include <stdlib.h>

#include "dropref/dr_optics.h"
#include "physical_internal.h"
#include "render_rgb.h"

static dr_vec3 along(dr_vec3 c, double r, dr_vec3 u)
{
    dr_vec3 p = {c.x + r * u.x, c.y + r * u.y, c.z + r * u.z};
    return p;
}

/* 1 when the segment from `origin` along unit `dir` over [0, tmax] meets an
 * opaque surface or a droplet other than `skip`. */
static int segment_blocked(const phys_ctx *c, dr_vec3 origin, dr_vec3 dir, double tmax,
                           uint32_t skip, phys_counters *counters)
{
    dr_ray ray = {origin, dir, 0.0, tmax};
    counters[PHYS_SEGMENTS] += 2;
    return dr_tracer_occluded_opaque(c->tracer, &ray) ||
           dr_tracer_droplet_blocked(c->tracer, &ray, skip);
}

dr_rgb phys_connect(const phys_ctx *c, dr_vec3 x, dr_vec3 normal, uint32_t droplet,
                    dr_vec3 light_dir, phys_counters *counters)
{
    dr_rgb sum = rgb_all(0.0);
    const dr_droplet *drop = &c->scene->droplets[droplet];
    double r = drop->radius;
    /* The point in sphere units (centre at the origin, radius 1). */
    dr_vec3 p = {(x.x - drop->center.x) / r, (x.y - drop->center.y) / r, (x.z - drop->center.z) / r};
    if (!(p.x * p.x + p.y * p.y + p.z * p.z > 1.0))
        return sum; /* inside the droplet (overlap): no outside path */
    dr_vec3 to_sun = {-light_dir.x, -light_dir.y, -light_dir.z};
    double d = sqrt(p.x * p.x + p.y * p.y + p.z * p.z);
    double psi = acos(fmax(-1.0, fmin(1.0, (p.x * light_dir.x + p.y * light_dir.y +
                                            p.z * light_dir.z) / d)));
    double slack = asin(1.0 / d);
    counters[PHYS_CONNECTIONS]++;
    /* k = −1: the light reflected off the droplet; then the orders inside. */
    for (int k = -1; k < c->orders; k++) {
        /* The exit-angle range rules most orders out at once. */
        if (k >= 0 && (psi < c->exit_lo[k] - slack || psi > c->exit_hi[k] + slack))
            continue;
        dr_connection_result res = dr_connect_external(c->n, light_dir, p, k);
        for (int i = 0; i < res.count; i++) {
            const dr_sphere_path *path = &res.paths[i];
            if (!(path->jacobian > 0.0) || !isfinite(path->jacobian))
                continue;
            double w = c->polarized ? 0.5 * (path->ws + path->wp) : path->w;
            if (!(w > 0.0))
                continue;
            dr_vec3 q = along(drop->center, r, path->exit_point);
            dr_vec3 to_q = {q.x - x.x, q.y - x.y, q.z - x.z};
            double dist = sqrt(to_q.x * to_q.x + to_q.y * to_q.y + to_q.z * to_q.z);
            if (!(dist > 0.0))
                continue;
            dr_vec3 omega = {to_q.x / dist, to_q.y / dist, to_q.z / dist};
            double cosn = omega.x * normal.x + omega.y * normal.y + omega.z * normal.z;
            if (!(cosn > 0.0))
                continue;
            /* x → exit point, and entry point → the light: the droplet itself
             * is left out (both segments leave it outward). */
            if (segment_blocked(c, x, omega, dist, droplet, counters))
                continue;
            dr_vec3 a = along(drop->center, r, path->entry_point);
            if (segment_blocked(c, a, to_sun, INFINITY, droplet, counters))
                continue;
            dr_rgb beer = rgb_beer(c->chi, r * path->length);
            sum = rgb_add(sum, rgb_scale(beer, w * path->jacobian * cosn));
            counters[PHYS_CONNECTION_PATHS]++;
        }
    }
    return sum;
}

int phys_within_reach(const phys_ctx *c, dr_vec3 x, uint32_t droplet)
{
    const dr_droplet *d = &c->scene->droplets[droplet];
    double dx = x.x - d->center.x, dy = x.y - d->center.y, dz = x.z - d->center.z;
    double reach = PHYS_CONNECTION_REACH * d->radius;
    return dx * dx + dy * dy + dz * dz <= reach * reach;
}

dr_rgb phys_connect_all(const phys_ctx *c, dr_vec3 x, dr_vec3 normal, dr_vec3 light_dir,
                        phys_counters *counters)
{
    enum { STACK = 64 };
    uint32_t stack[STACK];
    uint32_t *list = stack;
    size_t n = dr_tracer_droplets_near(c->tracer, x, PHYS_CONNECTION_REACH, c->max_radius, stack,
                                       STACK);
    if (n > STACK) {
        /* A crowd: all of them, in index order, from the heap. */
        list = malloc(n * sizeof *list);
        if (!list)
            return rgb_all(0.0); /* defensive: a few bytes per droplet */
        size_t again = dr_tracer_droplets_near(c->tracer, x, PHYS_CONNECTION_REACH, c->max_radius,
                                               list, n);
        n = again < n ? again : n;
    }
    dr_rgb sum = rgb_all(0.0);
    for (size_t i = 0; i < n; i++)
        sum = rgb_add(sum, phys_connect(c, x, normal, list[i], light_dir, counters));
    if (list != stack)
        free(list);
    return sum;
}
