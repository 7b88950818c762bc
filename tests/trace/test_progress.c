/* test_progress.c — the tracer's build steps (dr_tracer_desc.progress,
 * dr_progress.h): the droplet BVH then the mesh BVH, each begun at 0,
 * never going back, ended once at 1 (or below 1 when the build fails, with
 * no later step), every call from the thread that called dr_tracer_create
 * although Embree reports from its build threads; and a tracer built with
 * progress answers queries bit for bit as one built without. */
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dropref/dr_trace.h"
#include "harness.h"

typedef struct log_t {
    pthread_t caller;
    int events, steps, open, bad, foreign;
    int stages[4];
    double fraction, last_fraction[4];
} log_t;

static void on_step(void *user, const dr_progress_event *e)
{
    log_t *log = user;
    log->events++;
    log->foreign += !pthread_equal(pthread_self(), log->caller);
    if (!log->open) {
        log->bad += e->fraction != 0.0 || e->last;
        if (log->steps < 4)
            log->stages[log->steps] = (int)e->stage;
        log->open = 1;
    } else {
        log->bad += e->fraction < log->fraction || e->fraction > 1.0;
    }
    log->fraction = e->fraction;
    if (e->last) {
        if (log->steps < 4)
            log->last_fraction[log->steps] = e->fraction;
        log->steps++;
        log->open = 0;
    }
}

int main(void)
{
    enum { N = 300000, RAYS = 2000, K = 4 };
    th_rng rng = th_rng_seeded(99);
    dr_droplet *drops = malloc(N * sizeof *drops);
    if (!drops)
        return 1;
    for (int i = 0; i < N; i++)
        drops[i] = (dr_droplet){{4 * th_uniform(&rng) - 2, 4 * th_uniform(&rng) - 2,
                                 4 * th_uniform(&rng) - 2},
                                0.002 + 0.01 * th_uniform(&rng)};
    float pos[9] = {-3, -3, 3, 3, -3, 3, 0, 3, 3};
    uint32_t idx[3] = {0, 1, 2};
    dr_mesh mesh = {0};
    mesh.positions = pos;
    mesh.vertex_count = 3;
    mesh.indices = idx;
    mesh.triangle_count = 1;
    dr_tracer_desc desc = {0};
    desc.droplets = drops;
    desc.droplet_count = N;
    desc.meshes = &mesh;
    desc.mesh_count = 1;
    dr_tracer *plain = NULL, *watched = NULL;
    dr_error err;
    th_check(dr_tracer_create(&desc, &plain, &err) == DR_OK, "plain build: %s", err.message);
    log_t log;
    memset(&log, 0, sizeof log);
    log.caller = pthread_self();
    desc.progress = on_step;
    desc.progress_user = &log;
    th_check(dr_tracer_create(&desc, &watched, &err) == DR_OK, "watched build: %s", err.message);
    printf("build of %d droplets and a mesh: %d progress events in %d steps\n", N, log.events,
           log.steps);
    th_check(log.steps == 2 && log.stages[0] == DR_PROGRESS_DROPLET_BVH &&
                 log.stages[1] == DR_PROGRESS_MESH_BVH && log.last_fraction[0] == 1.0 &&
                 log.last_fraction[1] == 1.0 && !log.open,
             "steps %d (%d, %d), ended at %g and %g", log.steps, log.stages[0], log.stages[1],
             log.last_fraction[0], log.last_fraction[1]);
    th_measure_le("events out of order (a begin not at 0, a fraction going back)", log.bad, 0);
    th_measure_le("events from a thread other than the caller's", log.foreign, 0);

    int differ = 0, hits = 0;
    for (int i = 0; plain && watched && i < RAYS; i++) {
        double a = 6.283185307179586 * th_uniform(&rng), z = 2 * th_uniform(&rng) - 1;
        dr_vec3 dir = {sqrt(1 - z * z) * cos(a), sqrt(1 - z * z) * sin(a), z};
        dr_ray ray = {{0, 0, 0}, dir, 0.0, INFINITY};
        dr_droplet_hit h0[K], h1[K];
        int n0 = dr_tracer_droplet_layers(plain, &ray, NULL, K, h0);
        int n1 = dr_tracer_droplet_layers(watched, &ray, NULL, K, h1);
        dr_opaque_hit o0, o1;
        int m0 = dr_tracer_intersect_opaque(plain, &ray, &o0);
        int m1 = dr_tracer_intersect_opaque(watched, &ray, &o1);
        hits += n0 + m0;
        differ += n0 != n1 || memcmp(h0, h1, (size_t)n0 * sizeof h0[0]) != 0 || m0 != m1 ||
                  (m0 && memcmp(&o0, &o1, sizeof o0) != 0);
    }
    printf("%d rays, %d hits\n", RAYS, hits);
    th_measure_le("rays answered differently with progress on", differ, 0);
    dr_tracer_destroy(plain);
    dr_tracer_destroy(watched);

    /* A droplet the rule refuses: the droplet step ends below 1, no mesh step. */
    drops[N / 2].radius = -1.0;
    memset(&log, 0, sizeof log);
    log.caller = pthread_self();
    dr_tracer *bad = NULL;
    dr_status s = dr_tracer_create(&desc, &bad, &err);
    th_check(s == DR_ERR_INVALID && bad == NULL && log.steps == 1 &&
                 log.stages[0] == DR_PROGRESS_DROPLET_BVH && log.last_fraction[0] < 1.0 &&
                 !log.open,
             "failed build: status %d, %d steps, ended at %g (%s)", (int)s, log.steps,
             log.last_fraction[0], err.message);
    free(drops);
    return th_finish("test_trace_progress");
}
