/* test_layers.c — the depth-peeling query against a brute-force sorted list
 * of front hits (__float128), K = 1..8, in a cluster of overlapping droplets
 * with exact duplicates (ties broken by index), clipped ray segments
 * (tmin > 0, tmax = a stand-in opaque distance) and origins inside spheres. */
#include "harness.h"

#include "trace_ref.h"

#include <stdio.h>
#include <string.h>

enum { MAX_K = 8, BASE_COUNT = 300, DUPLICATES = 12, STACK = 40 };

static const double eps = DBL_EPSILON;

static double uniform(th_rng *rng, double lo, double hi)
{
    return lo + (hi - lo) * th_uniform(rng);
}

/* The tangent band of test_droplets.c: hit or miss undecidable in double. */
static int in_tangent_band(const dr_ray *ray, const dr_droplet *d)
{
    ref_q fx = (ref_q)ray->origin.x - d->center.x, fy = (ref_q)ray->origin.y - d->center.y,
          fz = (ref_q)ray->origin.z - d->center.z;
    ref_q b = fx * ray->dir.x + fy * ray->dir.y + fz * ray->dir.z;
    ref_q ff = fx * fx + fy * fy + fz * fz;
    ref_q r = d->radius;
    ref_q delta = b * b - (ff - r * r);
    double band = 16.0 * eps * ((double)d->radius * (double)sqrtq(ff) + d->radius * d->radius);
    /* Also undecidable: the origin on the sphere, or t on a segment end. */
    return fabsq(delta) <= (ref_q)band || fabsq(ff - r * r) <= (ref_q)(16.0 * eps) * ff;
}

int main(void)
{
    th_rng rng = th_rng_seeded(77);
    /* BASE_COUNT random droplets, DUPLICATES copies of random ones, then a
     * STACK of identical copies of one droplet: Embree cannot split those
     * and visits them in an order of its own, so the K-buffer's index
     * tie-break is what makes the layers come out in index order. */
    size_t count = BASE_COUNT + DUPLICATES + STACK;
    dr_droplet *drops = malloc(count * sizeof *drops);
    for (size_t i = 0; i < BASE_COUNT; i++) {
        drops[i].center = (dr_vec3){uniform(&rng, -2, 2), uniform(&rng, -2, 2),
                                    uniform(&rng, -2, 2)};
        drops[i].radius = uniform(&rng, 0.3, 1.0);
    }
    /* Exact copies at larger indices: their hits tie exactly in t. */
    for (size_t i = BASE_COUNT; i < BASE_COUNT + DUPLICATES; i++)
        drops[i] = drops[(size_t)(th_uniform(&rng) * BASE_COUNT)];
    for (size_t i = BASE_COUNT + DUPLICATES; i < count; i++)
        drops[i] = drops[BASE_COUNT / 2];

    dr_tracer_desc desc = {0};
    desc.droplets = drops;
    desc.droplet_count = count;
    dr_tracer *tracer = NULL;
    dr_error err;
    if (dr_tracer_create(&desc, &tracer, &err) != DR_OK) {
        printf("dr_tracer_create: %s\n", err.message);
        return EXIT_FAILURE;
    }

    int rays = 2500, queries = 0, wrong = 0, band = 0, rays_with_ties = 0;
    int full_lists = 0, clipped = 0, out_of_range = 0, inside_origins = 0;
    double max_rel_t = 0.0;
    long long layers_seen = 0;
    for (int i = 0; i < rays; i++) {
        dr_ray ray;
        dr_vec3 o = {uniform(&rng, -4, 4), uniform(&rng, -4, 4), uniform(&rng, -4, 4)};
        if (i % 3 == 0) {
            /* aimed through a duplicated droplet or the stack: ties guaranteed */
            size_t dup = BASE_COUNT + (size_t)(th_uniform(&rng) * (DUPLICATES + STACK));
            ray = ref_aimed_ray(o, &drops[dup], 0.9 * th_uniform(&rng), &rng);
        } else {
            ray.origin = o;
            ray.dir = ref_random_unit(&rng);
            ray.tmin = 0.0;
            ray.tmax = INFINITY;
        }
        if (i % 4 == 1) { /* a segment: tmin > 0 and an "opaque" tmax */
            ray.tmin = uniform(&rng, 0.0, 2.0);
            ray.tmax = ray.tmin + uniform(&rng, 0.5, 6.0);
            clipped++;
        }
        for (size_t j = 0; j < count; j++) {
            double dx = o.x - drops[j].center.x, dy = o.y - drops[j].center.y,
                   dz = o.z - drops[j].center.z;
            if (dx * dx + dy * dy + dz * dz < drops[j].radius * drops[j].radius) {
                inside_origins++;
                break;
            }
        }
        ref_hit ref[MAX_K];
        int nref = ref_all_hits(&ray, drops, count, ref, MAX_K);
        int tie = 0;
        for (int k = 1; k < nref; k++)
            tie |= ref[k].t == ref[k - 1].t;
        rays_with_ties += tie;
        for (int K = 1; K <= MAX_K; K++) {
            dr_droplet_hit hits[MAX_K];
            int n = dr_tracer_droplet_layers(tracer, &ray, NULL, K, hits);
            int expect = nref < K ? nref : K;
            queries++;
            layers_seen += n;
            full_lists += n == K;
            int bad = n != expect;
            for (int k = 0; k < n && k < expect && !bad; k++) {
                if (hits[k].t < ray.tmin || hits[k].t > ray.tmax)
                    out_of_range++;
                if (hits[k].droplet != ref[k].index) {
                    /* distinct droplets at t equal to 1e-12: order undecidable */
                    ref_hit other;
                    if (!ref_front_hit(&ray, &drops[hits[k].droplet], hits[k].droplet, &other) ||
                        fabsq(other.t - ref[k].t) > (ref_q)1e-12 * ref[k].t)
                        bad = 1;
                    continue;
                }
                double rel = (double)(fabsq((ref_q)hits[k].t - ref[k].t) / ref[k].t);
                max_rel_t = fmax(max_rel_t, rel);
            }
            if (bad) {
                int explained = 0;
                for (int k = 0; k < n; k++)
                    explained |= in_tangent_band(&ray, &drops[hits[k].droplet]);
                for (int k = 0; k < expect; k++)
                    explained |= in_tangent_band(&ray, &drops[ref[k].index]);
                if (explained) {
                    band++;
                } else {
                    wrong++;
                    if (wrong <= 5)
                        printf("ray %d K=%d: got %d hits, reference %d (first %u vs %u)\n",
                               i, K, n, expect, n ? hits[0].droplet : 0u,
                               expect ? ref[0].index : 0u);
                }
            }
        }
    }
    printf("%d rays x K = 1..%d: %d queries, %lld layers, %d full K-buffers, "
           "%d rays with exact ties, %d clipped segments, %d origins inside a sphere, "
           "%d band cases\n",
           rays, MAX_K, queries, layers_seen, full_lists, rays_with_ties, clipped,
           inside_origins, band);
    th_check(rays_with_ties >= 100, "only %d rays exercise the tie-break", rays_with_ties);
    th_check(full_lists >= queries / 4, "only %d of %d queries fill the K-buffer",
             full_lists, queries);
    th_check(inside_origins >= 100, "only %d origins inside a sphere", inside_origins);
    th_measure_le("layer lists different from the brute-force list", wrong, 0);
    th_measure_le("hits outside [tmin, tmax]", out_of_range, 0);
    th_measure_le("undecidable (tangent band) cases", band, queries / 1000);
    th_measure_le("max rel |t - t_ref| over all layers", max_rel_t, 1e-12);

    /* max_layers ≤ 0 asks for nothing. */
    dr_droplet_hit none;
    dr_ray through = {{-10, 0, 0}, {1, 0, 0}, 0.0, INFINITY};
    th_check(dr_tracer_droplet_layers(tracer, &through, NULL, 0, &none) == 0,
             "max_layers 0 returned hits");
    th_check(dr_tracer_droplet_layers(tracer, &through, NULL, -3, &none) == 0,
             "max_layers -3 returned hits");

    dr_tracer_destroy(tracer);
    free(drops);
    return th_finish("trace_layers");
}
