/* test_threads.c — one tracer queried from two threads at once gives the
 * same hits, bit for bit, as one thread alone (all per-ray state lives on the
 * caller's stack). */
#include "harness.h"

#include "trace_ref.h"

#include <pthread.h>
#include <stdio.h>
#include <string.h>

enum { DROPS = 10000, RAYS = 20000, K = 4 };

typedef struct ray_result {
    int layers;
    dr_droplet_hit hits[K];
    int opaque;
    dr_opaque_hit hit;
    int occluded;
} ray_result;

typedef struct job {
    const dr_tracer *tracer;
    const dr_ray *rays;
    ray_result *out;
    const dr_silhouette *sil;
} job;

static void trace_all(const job *j)
{
    for (int i = 0; i < RAYS; i++) {
        ray_result *r = &j->out[i];
        memset(r, 0, sizeof *r);
        r->opaque = dr_tracer_intersect_opaque(j->tracer, &j->rays[i], &r->hit);
        dr_ray peel = j->rays[i];
        if (r->opaque)
            peel.tmax = r->hit.t;
        r->layers = dr_tracer_droplet_layers(j->tracer, &peel, j->sil, K, r->hits);
        r->occluded = dr_tracer_droplet_occluded(j->tracer, &peel, j->sil);
    }
}

static void *thread_main(void *arg)
{
    trace_all(arg);
    return NULL;
}

static int same_vec(dr_vec3 a, dr_vec3 b)
{
    return a.x == b.x && a.y == b.y && a.z == b.z;
}

static int same_result(const ray_result *a, const ray_result *b)
{
    if (a->layers != b->layers || a->opaque != b->opaque || a->occluded != b->occluded)
        return 0;
    for (int k = 0; k < a->layers; k++)
        if (a->hits[k].t != b->hits[k].t || a->hits[k].droplet != b->hits[k].droplet ||
            !same_vec(a->hits[k].point, b->hits[k].point) ||
            !same_vec(a->hits[k].normal, b->hits[k].normal))
            return 0;
    if (a->opaque && (a->hit.t != b->hit.t || a->hit.mesh != b->hit.mesh ||
                      a->hit.prim != b->hit.prim || !same_vec(a->hit.normal, b->hit.normal)))
        return 0;
    return 1;
}

int main(void)
{
    th_rng rng = th_rng_seeded(31337);
    dr_droplet *drops = malloc(DROPS * sizeof *drops);
    for (int i = 0; i < DROPS; i++)
        drops[i] = (dr_droplet){{10 * th_uniform(&rng) - 5, 10 * th_uniform(&rng) - 5,
                                 10 * th_uniform(&rng) - 5},
                                0.02 + 0.18 * th_uniform(&rng)};
    float ground[12] = {-30, -6, -30, -30, -6, 30, 30, -6, 30, 30, -6, -30};
    uint32_t quads[6] = {0, 1, 2, 0, 2, 3};
    dr_mesh mesh = {4, ground, 2, quads, {0.5, 0.5, 0.5}};
    dr_tracer_desc desc = {0};
    desc.droplets = drops;
    desc.droplet_count = DROPS;
    desc.meshes = &mesh;
    desc.mesh_count = 1;
    dr_tracer *tracer = NULL;
    dr_error err;
    if (dr_tracer_create(&desc, &tracer, &err) != DR_OK) {
        printf("dr_tracer_create: %s\n", err.message);
        return EXIT_FAILURE;
    }
    dr_ray *rays = malloc(RAYS * sizeof *rays);
    dr_vec3 eye = {0, 2, 14};
    for (int i = 0; i < RAYS; i++) {
        dr_vec3 u = ref_random_unit(&rng);
        rays[i] = (dr_ray){eye, ref_normalize((dr_vec3){0.6 * u.x, 0.6 * u.y - 0.2, -1.0}),
                           0.0, INFINITY};
    }
    dr_silhouette sil = {DR_SILHOUETTE_HEMISPHERE, DR_POLE_EYE, eye, {0, 0, 1}};

    ray_result *single = malloc(RAYS * sizeof *single);
    ray_result *a = malloc(RAYS * sizeof *a);
    ray_result *b = malloc(RAYS * sizeof *b);
    job j0 = {tracer, rays, single, &sil};
    trace_all(&j0);
    job ja = {tracer, rays, a, &sil}, jb = {tracer, rays, b, &sil};
    pthread_t ta, tb;
    int started = pthread_create(&ta, NULL, thread_main, &ja) == 0;
    started &= pthread_create(&tb, NULL, thread_main, &jb) == 0;
    th_check(started, "pthread_create failed");
    if (!started)
        return th_finish("trace_threads");
    pthread_join(ta, NULL);
    pthread_join(tb, NULL);

    int differ = 0, layers = 0, opaque = 0;
    for (int i = 0; i < RAYS; i++) {
        differ += !same_result(&single[i], &a[i]);
        differ += !same_result(&single[i], &b[i]);
        layers += single[i].layers;
        opaque += single[i].opaque;
    }
    printf("%d rays, %d droplets: %d droplet layers, %d opaque hits\n", RAYS, DROPS, layers,
           opaque);
    th_check(layers > RAYS && opaque > RAYS / 10, "too few hits to compare");
    th_measure_le("results of 2 concurrent threads different from 1 thread", differ, 0);

    dr_tracer_destroy(tracer);
    free(single);
    free(a);
    free(b);
    free(rays);
    free(drops);
    return th_finish("trace_threads");
}
