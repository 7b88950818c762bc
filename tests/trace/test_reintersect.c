/* test_reintersect.c — spawning rays from droplet hits (the physical
 * backend's light paths, docs/model.md §13), the property test of pbrt-v4's
 * FullSphere.Reintersect: one seed per iteration, radii 1e-6 … 1e4, the
 * sphere up to 1e6 from the world origin and the ray origin up to 1e6 from
 * the sphere. For each iteration:
 *
 *  1. a ray aimed at the sphere hits it (dr_tracer_droplet_nearest), on the
 *     sphere to a few ulp of the coordinates (__float128 distance);
 *  2. rays spawned outward from the hit (the mirror direction and random
 *     outward directions) never meet the droplet again with the exclusion;
 *     without it, only rays within the rounding of the spawn point of the
 *     tangent plane may (|(n, d)| ≤ 64 · ulp(coordinates) / r), and never
 *     farther than that rounding;
 *  3. the far root of a ray spawned inward (dr_droplet_exit) agrees with the
 *     __float128 solve of the same double ray to the conditioning the test
 *     derives, its exit point lies on the sphere, and a ray leaving through
 *     it outward again meets nothing of that droplet.
 * A second droplet far from the first keeps the BVH non-trivial.
 */
#include <float.h>
#include <math.h>
#include "quad_ref.h"
#include <stdio.h>

#include "harness.h"
#include "trace_ref.h"

static double dot(dr_vec3 a, dr_vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }

/* A unit direction on the hemisphere around n (random). */
static dr_vec3 hemisphere_dir(th_rng *rng, dr_vec3 n, int outward)
{
    dr_vec3 d = ref_random_unit(rng);
    if ((dot(d, n) < 0) == (outward != 0)) {
        d.x = -d.x;
        d.y = -d.y;
        d.z = -d.z;
    }
    return d;
}

/* The __float128 far root of origin + t dir on d (largest root). */
static ref_q far_root(dr_vec3 o, dr_vec3 dir, const dr_droplet *d)
{
    ref_q fx = (ref_q)o.x - d->center.x, fy = (ref_q)o.y - d->center.y,
          fz = (ref_q)o.z - d->center.z;
    ref_q a = (ref_q)dir.x * dir.x + (ref_q)dir.y * dir.y + (ref_q)dir.z * dir.z;
    ref_q b = fx * dir.x + fy * dir.y + fz * dir.z;
    ref_q c = fx * fx + fy * fy + fz * fz - (ref_q)d->radius * d->radius;
    ref_q disc = b * b - a * c;
    if (disc < 0)
        disc = 0;
    return (-b + sqrtq(disc)) / a;
}

int main(void)
{
    enum { ITERATIONS = 4000, SPAWNS = 8 };
    int misses = 0, rehit_excluded = 0, rehit_far = 0, exit_rehits = 0;
    double worst_surface = 0, worst_exit = 0, worst_t = 0, worst_rehit_cos = 0;
    int rehits_unexcluded = 0;
    for (int it = 0; it < ITERATIONS; it++) {
        th_rng rng = th_rng_seeded(0x5EED0000ull + (unsigned long long)it);
        double r = pow(10.0, -6.0 + 10.0 * th_uniform(&rng));
        double place = pow(10.0, -3.0 + 9.0 * th_uniform(&rng)); /* |centre| ≤ 1e6 */
        dr_vec3 cu = ref_random_unit(&rng);
        dr_droplet drops[2];
        drops[0].center = (dr_vec3){cu.x * place, cu.y * place, cu.z * place};
        drops[0].radius = r;
        drops[1].center = (dr_vec3){-cu.x * place - 10 * r, cu.y * place, 3 * r};
        drops[1].radius = 0.5 * r;
        dr_tracer_desc td = {0};
        td.droplets = drops;
        td.droplet_count = 2;
        dr_tracer *tracer = NULL;
        dr_error err;
        if (dr_tracer_create(&td, &tracer, &err) != DR_OK) {
            printf("FAIL: iteration %d: %s\n", it, err.message);
            return 1;
        }
        double dist = r * (1.0 + pow(10.0, -4.0 + 10.0 * th_uniform(&rng) * (log10(1e6 / r) + 4.0) / 10.0));
        dr_vec3 ou = ref_random_unit(&rng);
        dr_vec3 origin = {drops[0].center.x + ou.x * dist, drops[0].center.y + ou.y * dist,
                          drops[0].center.z + ou.z * dist};
        dr_ray ray = ref_aimed_ray(origin, &drops[0], 0.98 * th_uniform(&rng), &rng);
        dr_droplet_hit hit;
        if (!dr_tracer_droplet_nearest(tracer, &ray, DR_NO_DROPLET, &hit) || hit.droplet != 0) {
            misses++;
            dr_tracer_destroy(tracer);
            continue;
        }
        /* Rounding scale of the coordinates involved. */
        double mag = fmax(fmax(fabs(hit.point.x), fabs(hit.point.y)), fabs(hit.point.z));
        mag = fmax(mag, fmax(fmax(fabs(drops[0].center.x), fabs(drops[0].center.y)),
                             fabs(drops[0].center.z)));
        double ulp = DBL_EPSILON * fmax(mag, r);
        worst_surface = fmax(worst_surface, (double)ref_sphere_distance(hit.point, &drops[0]) / ulp);

        for (int s = 0; s < SPAWNS; s++) {
            /* Outward: the mirror direction first, then random ones. */
            dr_vec3 d;
            if (s == 0) {
                double k = 2 * dot(ray.dir, hit.normal);
                d = ref_normalize((dr_vec3){ray.dir.x - k * hit.normal.x, ray.dir.y - k * hit.normal.y,
                                            ray.dir.z - k * hit.normal.z});
            } else {
                d = hemisphere_dir(&rng, hit.normal, 1);
            }
            dr_ray out = {hit.point, d, 0.0, INFINITY};
            dr_droplet_hit again;
            if (dr_tracer_droplet_nearest(tracer, &out, 0, &again) && again.droplet == 0)
                rehit_excluded++;
            if (dr_tracer_droplet_nearest(tracer, &out, DR_NO_DROPLET, &again) && again.droplet == 0) {
                rehits_unexcluded++;
                double cosn = dot(d, hit.normal);
                worst_rehit_cos = fmax(worst_rehit_cos, cosn);
                if (cosn > 64 * ulp / r || again.t > 64 * ulp)
                    rehit_far++;
            }
            /* Inward: the far root. */
            dr_vec3 in = hemisphere_dir(&rng, hit.normal, 0);
            dr_sphere_exit e = dr_droplet_exit(&drops[0], hit.normal, in);
            ref_q t_ref = far_root(hit.point, in, &drops[0]);
            /* t = −2r(n, d) from the unit normal of the re-projected point;
             * the point is off the sphere by ≤ a few ulp (δ), which moves the
             * far root by ≤ δ / |cos| (plus a few ulp of r). */
            double cosn = fabs(dot(in, hit.normal));
            double bound = 8 * ulp / fmax(cosn, 1e-300) + 16 * DBL_EPSILON * r;
            worst_t = fmax(worst_t, fabs(e.t - (double)t_ref) / bound);
            worst_exit = fmax(worst_exit, (double)ref_sphere_distance(e.point, &drops[0]) / ulp);
            /* Leaving through the exit point, any outward direction: nothing
             * of this droplet (with the exclusion the integrator uses). */
            dr_vec3 o2 = hemisphere_dir(&rng, e.normal, 1);
            dr_ray leave = {e.point, o2, 0.0, INFINITY};
            if (dr_tracer_droplet_nearest(tracer, &leave, 0, &again) && again.droplet == 0)
                exit_rehits++;
        }
        dr_tracer_destroy(tracer);
    }
    printf("iterations %d, spawns %d each; unexcluded grazing re-hits %d (largest (n, d) %.3g)\n",
           ITERATIONS, SPAWNS, rehits_unexcluded, worst_rehit_cos);
    th_measure_le("aimed rays that missed their sphere", misses, 0);
    th_measure_le("hit point off the sphere (ulp of the coordinates)", worst_surface, 4);
    th_measure_le("outward spawns re-hitting the droplet (excluded)", rehit_excluded, 0);
    th_measure_le("unexcluded re-hits beyond the spawn point's rounding", rehit_far, 0);
    th_measure_le("far root error / derived bound", worst_t, 1);
    /* n' carries ≤ 3 ulp of norm error, R·n' and the sum one rounding each. */
    th_measure_le("exit point off the sphere (ulp of the coordinates)", worst_exit, 8);
    th_measure_le("rays leaving the exit point re-hitting the droplet", exit_rehits, 0);
    return th_finish("trace_reintersect");
}
