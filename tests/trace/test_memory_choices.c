/* test_memory_choices.c — the tracer's memory choices (dr_tracer_desc:
 * borrowed or copied droplets, Embree's compact flag, build quality,
 * droplets per Embree primitive) change no query result.
 *
 * The reference is the default tracer, whose queries test_layers.c and
 * test_droplets.c hold to a brute-force __float128 trace. Every other
 * configuration must return the same hits bit for bit — t, point, normal,
 * droplet, order — for K = 1, 3 and 8 layers, both silhouettes, and the
 * same occlusion answers, on a cloud with overlapping droplets, exact
 * duplicates, a stack of identical copies, tiny and large radii, and rays
 * from inside spheres. The bytes Embree holds per droplet are printed for
 * each configuration; clusters of 4 must take less than half the default's.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dropref/dr_tables.h"
#include "dropref/dr_trace.h"
#include "harness.h"

enum { COUNT = 3000, RAYS = 4000 };

static double uniform(th_rng *rng, double lo, double hi) { return lo + (hi - lo) * th_uniform(rng); }

static dr_droplet *cloud(th_rng *rng)
{
    dr_droplet *d = malloc(COUNT * sizeof *d);
    for (int i = 0; i < COUNT; i++) {
        d[i].center = (dr_vec3){uniform(rng, -1, 1), uniform(rng, -1, 1), uniform(rng, -1, 1)};
        double u = th_uniform(rng);
        d[i].radius = u < 0.05 ? 1e-5 : (u < 0.1 ? 0.4 : uniform(rng, 0.005, 0.05));
    }
    for (int i = 0; i < 20; i++)
        d[COUNT - 40 + i] = d[(int)(th_uniform(rng) * 1000)]; /* exact duplicates */
    for (int i = 0; i < 20; i++)
        d[COUNT - 20 + i] = d[7]; /* a stack of one droplet */
    return d;
}

static dr_ray random_ray(th_rng *rng, const dr_droplet *drops)
{
    dr_ray r;
    if (th_uniform(rng) < 0.1) {
        r.origin = drops[(int)(th_uniform(rng) * COUNT)].center; /* from inside */
    } else {
        double a = uniform(rng, 0, 2 * DR_PI), z = uniform(rng, -1, 1), s = sqrt(1 - z * z);
        r.origin = (dr_vec3){3 * s * cos(a), 3 * s * sin(a), 3 * z};
    }
    dr_vec3 target = {uniform(rng, -0.8, 0.8), uniform(rng, -0.8, 0.8), uniform(rng, -0.8, 0.8)};
    dr_vec3 d = {target.x - r.origin.x, target.y - r.origin.y, target.z - r.origin.z};
    double len = sqrt(d.x * d.x + d.y * d.y + d.z * d.z);
    if (len == 0.0)
        d = (dr_vec3){0, 0, -1}, len = 1.0;
    r.dir = (dr_vec3){d.x / len, d.y / len, d.z / len};
    r.tmin = th_uniform(rng) < 0.2 ? uniform(rng, 0.0, 1.0) : 0.0;
    r.tmax = th_uniform(rng) < 0.2 ? uniform(rng, 1.0, 4.0) : (double)INFINITY;
    return r;
}

static int same_hits(const dr_droplet_hit *a, const dr_droplet_hit *b, int n)
{
    for (int k = 0; k < n; k++)
        if (memcmp(&a[k].t, &b[k].t, sizeof a[k].t) || memcmp(&a[k].point, &b[k].point, sizeof a[k].point) ||
            memcmp(&a[k].normal, &b[k].normal, sizeof a[k].normal) || a[k].droplet != b[k].droplet)
            return 0;
    return 1;
}

typedef struct choice {
    const char *name;
    int borrow, compact, cluster;
    dr_build_quality quality;
} choice;

/* The brute-force answer of dr_tracer_droplets_near: every index, ascending. */
static size_t near_brute(const dr_droplet *drops, dr_vec3 p, double scale, uint32_t *out)
{
    size_t n = 0;
    for (uint32_t i = 0; i < COUNT; i++) {
        double dx = p.x - drops[i].center.x, dy = p.y - drops[i].center.y,
               dz = p.z - drops[i].center.z, reach = scale * drops[i].radius;
        if (dx * dx + dy * dy + dz * dz <= reach * reach)
            out[n++] = i;
    }
    return n;
}

/* The physical backend's queries (nearest with an exclusion, blocked, the
 * droplets near a point), counted where they differ from the default
 * tracer's answer (nearest, blocked; skipped when `tracer` is that one) or
 * from brute force (near): cluster
 * members must be visited one by one in all three. */
static long physics_queries_differing(const dr_tracer *reference, const dr_tracer *tracer,
                                      const dr_droplet *drops, const dr_ray *rays)
{
    static uint32_t got[COUNT], want[COUNT];
    long differing = 0;
    for (int i = 0; i < RAYS; i += 4) {
        uint32_t exclude = (i / 4) % 3 == 0 ? UINT32_MAX : (uint32_t)((i * 7919u) % COUNT);
        double max_radius = 0.4;
        if (reference != tracer) {
            dr_droplet_hit a, b;
            int na = dr_tracer_droplet_nearest(reference, &rays[i], exclude, &a);
            int nb = dr_tracer_droplet_nearest(tracer, &rays[i], exclude, &b);
            differing += na != nb || !same_hits(&a, &b, na);
            differing += dr_tracer_droplet_blocked(reference, &rays[i], exclude) !=
                         dr_tracer_droplet_blocked(tracer, &rays[i], exclude);
        }
        double scale = (i / 4) % 2 ? 1.0 : 30.0;
        size_t n = dr_tracer_droplets_near(tracer, rays[i].origin, scale, max_radius, got, COUNT);
        size_t m = near_brute(drops, rays[i].origin, scale, want);
        differing += n != m || (n <= COUNT && memcmp(got, want, n * sizeof *got) != 0);
    }
    return differing;
}

int main(void)
{
    th_rng rng = th_rng_seeded(2024);
    dr_droplet *drops = cloud(&rng);
    dr_ray *rays = malloc(RAYS * sizeof *rays);
    for (int i = 0; i < RAYS; i++)
        rays[i] = random_ray(&rng, drops);
    dr_silhouette sil = {DR_SILHOUETTE_HEMISPHERE, DR_POLE_EYE, {0.3, 2.0, 2.5}, {0, 0, 1}};
    static const choice choices[] = {
        {"default", 0, 0, 0, DR_BUILD_QUALITY_DEFAULT},
        {"borrowed", 1, 0, 0, DR_BUILD_QUALITY_DEFAULT},
        {"compact", 0, 1, 0, DR_BUILD_QUALITY_DEFAULT},
        {"low quality", 0, 0, 0, DR_BUILD_QUALITY_LOW},
        {"high quality", 0, 0, 0, DR_BUILD_QUALITY_HIGH},
        {"clusters of 2", 0, 0, 2, DR_BUILD_QUALITY_DEFAULT},
        {"clusters of 3", 1, 0, 3, DR_BUILD_QUALITY_DEFAULT},
        {"clusters of 4", 1, 0, 4, DR_BUILD_QUALITY_DEFAULT},
        {"clusters of 4, compact", 1, 1, 4, DR_BUILD_QUALITY_DEFAULT},
        {"clusters of 8, compact, low", 1, 1, 8, DR_BUILD_QUALITY_LOW},
        {"clusters of 16", 1, 0, 16, DR_BUILD_QUALITY_DEFAULT},
    };
    enum { CHOICES = sizeof choices / sizeof choices[0] };
    dr_tracer *tracers[CHOICES];
    double bytes[CHOICES];
    dr_error err;
    for (int c = 0; c < CHOICES; c++) {
        dr_tracer_desc desc = {0};
        desc.droplets = drops;
        desc.droplet_count = COUNT;
        desc.borrow_droplets = choices[c].borrow;
        desc.compact = choices[c].compact;
        desc.cluster = choices[c].cluster;
        desc.build_quality = choices[c].quality;
        tracers[c] = NULL;
        if (!th_check(dr_tracer_create(&desc, &tracers[c], &err) == DR_OK, "%s: %s",
                      choices[c].name, err.message))
            return th_finish("trace_memory_choices");
        dr_tracer_stats st;
        dr_tracer_get_stats(tracers[c], &st);
        bytes[c] = (double)st.embree_bytes / COUNT;
        printf("%-30s Embree %.1f B/droplet\n", choices[c].name, bytes[c]);
    }
    static const int ks[] = {1, 3, 8};
    for (int c = 1; c < CHOICES; c++) {
        long differing = 0;
        for (int i = 0; i < RAYS; i++)
            for (int s = 0; s < 2; s++)
                for (int kk = 0; kk < 3; kk++) {
                    dr_droplet_hit a[8], b[8];
                    const dr_silhouette *sp = s ? &sil : NULL;
                    int na = dr_tracer_droplet_layers(tracers[0], &rays[i], sp, ks[kk], a);
                    int nb = dr_tracer_droplet_layers(tracers[c], &rays[i], sp, ks[kk], b);
                    differing += na != nb || !same_hits(a, b, na);
                    if (kk == 0)
                        differing += dr_tracer_droplet_occluded(tracers[0], &rays[i], sp) !=
                                     dr_tracer_droplet_occluded(tracers[c], &rays[i], sp);
                }
        char label[96];
        snprintf(label, sizeof label, "%s: queries differing from the default", choices[c].name);
        th_measure_le(label, (double)differing, 0.0);
        snprintf(label, sizeof label, "%s: physics' queries differing from brute force",
                 choices[c].name);
        th_measure_le(label, (double)physics_queries_differing(tracers[0], tracers[c], drops, rays), 0.0);
    }
    th_measure_le("default: physics' queries differing from brute force",
                  (double)physics_queries_differing(tracers[0], tracers[0], drops, rays), 0.0);
    th_measure_le("clusters of 4: Embree bytes per droplet / the default's", bytes[7] / bytes[0],
                  0.5);
    /* A cluster size outside 0..16 is refused, naming the field. */
    dr_tracer_desc bad = {0};
    bad.droplets = drops;
    bad.droplet_count = COUNT;
    bad.cluster = 17;
    dr_tracer *t = NULL;
    th_check(dr_tracer_create(&bad, &t, &err) == DR_ERR_INVALID && strstr(err.message, "cluster"),
             "cluster 17 refused naming the field: %s", err.message);
    for (int c = 0; c < CHOICES; c++)
        dr_tracer_destroy(tracers[c]);
    free(rays);
    free(drops);
    return th_finish("trace_memory_choices");
}
