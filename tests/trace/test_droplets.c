/* test_droplets.c — nearest droplet hit against a brute-force __float128
 * reference: random scenes, far droplets (10^6 radii away), tiny (1e-6) and
 * huge (1e4) radii, far ray origins, and rays grazing the silhouette. */
#include "harness.h"

#include "trace_ref.h"

#include <stdio.h>
#include <string.h>

static const double eps = DBL_EPSILON;

typedef struct tally {
    int rays, hits, ref_hits;
    int hit_miss_wrong;   /* disagreement outside the tangent band */
    int hit_miss_band;    /* disagreement inside it (allowed) */
    int index_wrong;
    int index_tied;       /* a different droplet at the same t (allowed) */
    int occluded_wrong;
    double max_rel_t;     /* rays with sqrt(Δ) ≥ 1e-3 r */
    double max_t_over_bound;
    double max_surface;   /* | |p − c| − r | / (eps · max(r, |p|∞)) */
    double max_normal_over_bound;
} tally;

static double maxabs3(dr_vec3 v)
{
    return fmax(fabs(v.x), fmax(fabs(v.y), fabs(v.z)));
}

/* Reduced discriminant of droplet d along the ray, the distance |f| and
 * whether the origin is outside: for the tangent band. */
static ref_q ref_delta(const dr_ray *ray, const dr_droplet *d, ref_q *flen)
{
    ref_q fx = (ref_q)ray->origin.x - d->center.x, fy = (ref_q)ray->origin.y - d->center.y,
          fz = (ref_q)ray->origin.z - d->center.z;
    ref_q a = (ref_q)ray->dir.x * ray->dir.x + (ref_q)ray->dir.y * ray->dir.y +
              (ref_q)ray->dir.z * ray->dir.z;
    ref_q b = fx * ray->dir.x + fy * ray->dir.y + fz * ray->dir.z;
    ref_q r = d->radius;
    ref_q c = fx * fx + fy * fy + fz * fz - r * r;
    *flen = sqrtq(fx * fx + fy * fy + fz * fz);
    return (b * b - a * c) / a;
}

/* Δ within the rounding band of a double solve: hit or miss is undecidable. */
static int in_tangent_band(const dr_ray *ray, const dr_droplet *d)
{
    ref_q flen;
    ref_q delta = ref_delta(ray, d, &flen);
    double r = d->radius;
    double band = 16.0 * eps * (r * (double)flen + r * r);
    return fabsq(delta) <= (ref_q)band;
}

static void check_ray(const dr_tracer *tracer, const dr_droplet *drops, size_t count,
                      const dr_ray *ray, tally *t)
{
    dr_droplet_hit hit;
    int got = dr_tracer_droplet_layers(tracer, ray, NULL, 1, &hit);
    ref_hit ref[2];
    int nref = ref_all_hits(ray, drops, count, ref, 2);
    t->rays++;
    t->hits += got;
    t->ref_hits += nref > 0;
    if (dr_tracer_droplet_occluded(tracer, ray, NULL) != got)
        t->occluded_wrong++;
    if (got != (nref > 0)) {
        const dr_droplet *d = got ? &drops[hit.droplet] : &drops[ref[0].index];
        if (in_tangent_band(ray, d))
            t->hit_miss_band++;
        else
            t->hit_miss_wrong++;
        return;
    }
    if (!got)
        return;
    const dr_droplet *d = &drops[hit.droplet];
    const ref_hit *match = &ref[0];
    if (hit.droplet != ref[0].index) {
        ref_hit mine;
        int mine_hits = ref_front_hit(ray, d, hit.droplet, &mine);
        if (mine_hits && fabsq(mine.t - ref[0].t) <= (ref_q)1e-12 * ref[0].t) {
            t->index_tied++;
        } else if (in_tangent_band(ray, &drops[ref[0].index]) ||
                   (!mine_hits && in_tangent_band(ray, d))) {
            t->hit_miss_band++;
            return;
        } else {
            t->index_wrong++;
            return;
        }
        if (!mine_hits)
            return;
        ref[1] = mine;
        match = &ref[1];
    }
    double tref = (double)match->t;
    double terr = (double)fabsq((ref_q)hit.t - match->t);
    double r = d->radius;
    double sqrt_delta = (double)sqrtq(fmaxq(match->delta, 0));
    double fdist = sqrt((ray->origin.x - d->center.x) * (ray->origin.x - d->center.x) +
                        (ray->origin.y - d->center.y) * (ray->origin.y - d->center.y) +
                        (ray->origin.z - d->center.z) * (ray->origin.z - d->center.z));
    if (sqrt_delta >= 1e-3 * r)
        t->max_rel_t = fmax(t->max_rel_t, terr / tref);
    double bound = 1e-12 * tref + 16.0 * eps * r * fdist / fmax(sqrt_delta, 1e-300);
    t->max_t_over_bound = fmax(t->max_t_over_bound, terr / bound);
    double scale = fmax(r, maxabs3(hit.point));
    t->max_surface = fmax(t->max_surface, (double)ref_sphere_distance(hit.point, d) /
                                              (eps * scale));
    /* The normal comes from o + t·d − c: rounding of the origin, the centre
     * and t·d (a few eps of each), plus the t error moved along the ray. */
    double magnitude = maxabs3(ray->origin) + maxabs3(d->center) + tref + r;
    double nbound = (terr + 8.0 * eps * magnitude) / r;
    t->max_normal_over_bound = fmax(t->max_normal_over_bound,
                                    ref_normal_error(ray, match, d, hit.normal) / nbound);
}

static void report(const char *name, const tally *t, int grazing)
{
    char label[128];
    printf("-- %s: %d rays, %d hits (reference %d), band %d, tied %d\n", name,
           t->rays, t->hits, t->ref_hits, t->hit_miss_band, t->index_tied);
    th_check(t->hits >= t->rays / (grazing ? 4 : 10),
             "%s: only %d hits of %d rays, the scenario tests nothing", name,
             t->hits, t->rays);
    snprintf(label, sizeof label, "%s: hit/miss disagreements off the band", name);
    th_measure_le(label, t->hit_miss_wrong, 0);
    snprintf(label, sizeof label, "%s: wrong nearest droplet", name);
    th_measure_le(label, t->index_wrong, 0);
    snprintf(label, sizeof label, "%s: occluded != (layers > 0)", name);
    th_measure_le(label, t->occluded_wrong, 0);
    snprintf(label, sizeof label, "%s: max rel |t - t_ref| (sqrt D >= 1e-3 r)", name);
    th_measure_le(label, t->max_rel_t, 1e-12);
    snprintf(label, sizeof label, "%s: max |t - t_ref| / conditioning bound", name);
    th_measure_le(label, t->max_t_over_bound, 1.0);
    snprintf(label, sizeof label, "%s: max ||p-c|-r| / (eps max(r,|p|))", name);
    th_measure_le(label, t->max_surface, 4.0);
    snprintf(label, sizeof label, "%s: max normal error / bound", name);
    th_measure_le(label, t->max_normal_over_bound, 1.0);
    if (grazing)
        th_check(t->hit_miss_band <= t->rays / 4,
                 "%s: %d band cases of %d rays", name, t->hit_miss_band, t->rays);
}

static dr_tracer *make_tracer(const dr_droplet *drops, size_t count)
{
    dr_tracer_desc desc = {0};
    desc.droplets = drops;
    desc.droplet_count = count;
    dr_tracer *tracer = NULL;
    dr_error err;
    if (dr_tracer_create(&desc, &tracer, &err) != DR_OK) {
        printf("dr_tracer_create: %s\n", err.message);
        exit(EXIT_FAILURE);
    }
    return tracer;
}

static double uniform(th_rng *rng, double lo, double hi)
{
    return lo + (hi - lo) * th_uniform(rng);
}

static dr_vec3 uniform_box(th_rng *rng, dr_vec3 centre, double half)
{
    dr_vec3 p = {centre.x + uniform(rng, -half, half), centre.y + uniform(rng, -half, half),
                 centre.z + uniform(rng, -half, half)};
    return p;
}

/* A scene of `count` droplets in a cube, radii in [rmin, rmax]. */
static dr_droplet *cube_scene(th_rng *rng, size_t count, dr_vec3 centre, double half,
                              double rmin, double rmax)
{
    dr_droplet *drops = malloc(count * sizeof *drops);
    for (size_t i = 0; i < count; i++) {
        drops[i].center = uniform_box(rng, centre, half);
        drops[i].radius = uniform(rng, rmin, rmax);
    }
    return drops;
}

/* Rays from a cube of origins: half aimed at random droplets (impact in
 * [0, 1)), half in random directions; a quarter get a random [tmin, tmax]. */
static void run_scenario(const char *name, th_rng *rng, const dr_droplet *drops,
                         size_t count, dr_vec3 origin_centre, double origin_half,
                         int rays)
{
    dr_tracer *tracer = make_tracer(drops, count);
    tally t = {0};
    for (int i = 0; i < rays; i++) {
        dr_vec3 o = uniform_box(rng, origin_centre, origin_half);
        dr_ray ray;
        if (i % 2 == 0) {
            ray = ref_aimed_ray(o, &drops[(size_t)(th_uniform(rng) * (double)count)],
                                th_uniform(rng), rng);
        } else {
            ray.origin = o;
            ray.dir = ref_random_unit(rng);
            ray.tmin = 0.0;
            ray.tmax = INFINITY;
        }
        if (i % 4 == 1) {
            double scale = origin_half + sqrt((o.x - origin_centre.x) * (o.x - origin_centre.x));
            ray.tmin = uniform(rng, 0.0, 0.3) * scale;
            ray.tmax = ray.tmin + uniform(rng, 0.0, 2.0) * scale;
        }
        check_ray(tracer, drops, count, &ray, &t);
    }
    report(name, &t, 0);
    dr_tracer_destroy(tracer);
}

/* Rays aimed at impact 1 − δ, δ = ±10^-k (k = 1..16) and 0: the tangent. */
static void run_grazing(th_rng *rng, const dr_droplet *drops, size_t count, int rays)
{
    dr_tracer *tracer = make_tracer(drops, count);
    tally t = {0};
    for (int i = 0; i < rays; i++) {
        int k = 1 + i % 17;
        double delta = k == 17 ? 0.0 : pow(10.0, -(double)k);
        double impact = 1.0 - ((i / 17) % 2 ? delta : -delta);
        dr_vec3 o = uniform_box(rng, (dr_vec3){0, 0, 0}, 12.0);
        const dr_droplet *d = &drops[(size_t)(th_uniform(rng) * (double)count)];
        dr_ray ray = ref_aimed_ray(o, d, impact, rng);
        check_ray(tracer, drops, count, &ray, &t);
    }
    report("grazing", &t, 1);
    dr_tracer_destroy(tracer);
}

/* Axis-aligned rays grazing a droplet where its box touches it (the box
 * face's centre): a float ray rounded outward there leaves the box while the
 * exact ray still enters the sphere, so the tracer's padding is all that
 * keeps the hit. Coordinates ~10^3 make float rounding (~3e-5) exceed the
 * margin r·δ of the hit (δ ≤ 1e-5). */
static void run_box_tangent(th_rng *rng, int rays)
{
    enum { N = 1000 };
    dr_droplet *drops = cube_scene(rng, N, (dr_vec3){0, 0, 0}, 1000.0, 0.5, 2.0);
    dr_tracer *tracer = make_tracer(drops, N);
    tally t = {0};
    for (int i = 0; i < rays; i++) {
        const dr_droplet *d = &drops[(size_t)(th_uniform(rng) * N)];
        int along = i % 3, across = (along + 1 + (i / 3) % 2) % 3;
        double sign = (i / 6) % 2 ? 1.0 : -1.0;
        double delta = pow(10.0, -uniform(rng, 5.0, 9.0));
        double c[3] = {d->center.x, d->center.y, d->center.z};
        double o[3] = {c[0], c[1], c[2]};
        double dir[3] = {0, 0, 0};
        o[along] -= 3.0 * d->radius;
        o[across] += sign * d->radius * (1.0 - delta);
        dir[along] = 1.0;
        dr_ray ray = {{o[0], o[1], o[2]}, {dir[0], dir[1], dir[2]}, 0.0, INFINITY};
        check_ray(tracer, drops, N, &ray, &t);
    }
    report("box-tangent grazing", &t, 1);
    dr_tracer_destroy(tracer);
    free(drops);
}

int main(void)
{
    th_rng rng = th_rng_seeded(20240611);
    dr_vec3 zero = {0, 0, 0};

    dr_droplet *drops = cube_scene(&rng, 1000, zero, 10.0, 0.05, 0.6);
    run_scenario("random", &rng, drops, 1000, zero, 12.0, 10000);
    run_grazing(&rng, drops, 1000, 3400);
    free(drops);

    /* 10^6 radii from the ray origins, both ways round. */
    dr_vec3 far = {1e6, 2e5, -3e5};
    drops = cube_scene(&rng, 1000, far, 100.0, 1.0, 1.0);
    run_scenario("far droplets", &rng, drops, 1000, zero, 10.0, 2000);
    free(drops);
    drops = cube_scene(&rng, 1000, zero, 50.0, 1.0, 1.0);
    run_scenario("far origins", &rng, drops, 1000, far, 10.0, 2000);
    free(drops);

    drops = cube_scene(&rng, 1000, zero, 1.0, 1e-6, 1e-6);
    run_scenario("tiny radii 1e-6", &rng, drops, 1000, zero, 2.0, 2000);
    free(drops);

    drops = cube_scene(&rng, 200, zero, 1e5, 1e4, 1e4);
    run_scenario("huge radii 1e4", &rng, drops, 200, zero, 2e5, 2000);
    free(drops);

    run_box_tangent(&rng, 3000);

    return th_finish("trace_droplets");
}
