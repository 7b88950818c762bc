/* test_create.c — dr_tracer_create's checks and the degenerate scenes:
 * invalid droplets and meshes are rejected with their index in the message
 * (Embree would silently drop them), empty scenes answer "no hit", the
 * statistics are filled, and the build quality does not change any hit. */
#include "harness.h"

#include "trace_ref.h"

#include <stdio.h>
#include <string.h>

static void expect_invalid(const dr_tracer_desc *desc, const char *needle,
                           const char *needle2, const char *what)
{
    dr_tracer *tracer = (dr_tracer *)&tracer; /* must be reset to NULL */
    dr_error err;
    dr_error_clear(&err);
    dr_status st = dr_tracer_create(desc, &tracer, &err);
    th_check(st == DR_ERR_INVALID, "%s: status %d, expected DR_ERR_INVALID", what, (int)st);
    th_check(tracer == NULL, "%s: *out not NULL on failure", what);
    th_check(strstr(err.message, needle) != NULL &&
                 (needle2 == NULL || strstr(err.message, needle2) != NULL),
             "%s: message \"%s\" does not name \"%s\"%s%s", what, err.message, needle,
             needle2 ? " and " : "", needle2 ? needle2 : "");
    printf("%-34s -> %s\n", what, err.message);
    dr_tracer_destroy(st == DR_OK ? tracer : NULL);
}

static void check_invalid_droplets(void)
{
    enum { N = 20 };
    dr_droplet drops[N];
    for (int i = 0; i < N; i++)
        drops[i] = (dr_droplet){{(double)i, 0, 0}, 0.25};
    dr_tracer_desc desc = {0};
    desc.droplets = drops;
    desc.droplet_count = N;
    /* The rule text is dr_droplet_check's, the one the scene loader reports
     * too (tests/scene/test_parse.c expects the same words). */
    struct { size_t index; dr_droplet bad; const char *what, *rule; } cases[] = {
        {7, {{NAN, 0, 0}, 1.0}, "NaN centre", "centre (nan, 0, 0) is not finite"},
        {3, {{0, 0, 0}, 0.0}, "zero radius", "radius 0 is not a finite positive number"},
        {12, {{0, 0, 0}, -1.0}, "negative radius", "radius -1 is not a finite positive number"},
        {19, {{0, 0, 0}, INFINITY}, "infinite radius", "radius inf is not a finite positive"},
        {0, {{0, INFINITY, 0}, 1.0}, "infinite centre", "centre (0, inf, 0) is not finite"},
        {5, {{0, 0, 0}, NAN}, "NaN radius", "radius nan is not a finite positive number"},
        {9, {{0, 0, 0}, 1e-200}, "radius 1e-200",
         "radius 1e-200 is below 1e-150 (its square underflows double precision)"},
        {11, {{0, 0, 1e31}, 1.0}, "centre beyond float range",
         "|centre| + radius = 1e+31 exceeds 1e+18"},
    };
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        dr_droplet saved = drops[cases[c].index];
        drops[cases[c].index] = cases[c].bad;
        char needle[64];
        snprintf(needle, sizeof needle, "droplet %zu", cases[c].index);
        expect_invalid(&desc, needle, cases[c].rule, cases[c].what);
        drops[cases[c].index] = saved;
    }
    desc.droplets = NULL;
    expect_invalid(&desc, "droplets", NULL, "NULL droplets");
}

static void check_invalid_meshes(void)
{
    float pos[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    uint32_t idx[9] = {0, 1, 2, 0, 2, 1, 0, 1, 2};
    dr_mesh meshes[2] = {{3, pos, 1, idx, {0.5, 0.5, 0.5}}, {3, pos, 3, idx, {0.5, 0.5, 0.5}}};
    dr_tracer_desc desc = {0};
    desc.meshes = meshes;
    desc.mesh_count = 2;
    idx[7] = 3; /* mesh 1, triangle 2, corner 1 → vertex 3 of 3 */
    expect_invalid(&desc, "mesh 1", "triangle 2", "index out of range");
    idx[7] = 1;
    pos[4] = NAN;
    expect_invalid(&desc, "mesh 0", "vertex 1", "NaN vertex");
    pos[4] = 0;
    meshes[1].indices = NULL;
    expect_invalid(&desc, "mesh 1", "indices", "NULL indices");
    meshes[1].indices = idx;
    desc.build_quality = (dr_build_quality)9;
    expect_invalid(&desc, "build_quality", NULL, "unknown build quality");
    desc.build_quality = DR_BUILD_QUALITY_DEFAULT;
    dr_tracer *tracer = NULL;
    dr_error err;
    th_check(dr_tracer_create(&desc, &tracer, &err) == DR_OK, "valid meshes: %s", err.message);
    dr_tracer_destroy(tracer);
    th_check(dr_tracer_create(NULL, &tracer, &err) == DR_ERR_INVALID, "NULL desc accepted");
    th_check(dr_tracer_create(&desc, NULL, &err) == DR_ERR_INVALID, "NULL out accepted");
    dr_tracer_destroy(NULL);
}

static void check_empty(void)
{
    dr_tracer_desc desc = {0};
    dr_tracer *tracer = NULL;
    dr_error err;
    th_check(dr_tracer_create(&desc, &tracer, &err) == DR_OK, "empty scene: %s", err.message);
    if (tracer == NULL)
        return;
    th_rng rng = th_rng_seeded(5);
    int any = 0;
    for (int i = 0; i < 1000; i++) {
        dr_ray ray = {{th_uniform(&rng), th_uniform(&rng), th_uniform(&rng)},
                      ref_random_unit(&rng), 0.0, INFINITY};
        dr_droplet_hit h[4];
        dr_opaque_hit o;
        any += dr_tracer_droplet_layers(tracer, &ray, NULL, 4, h);
        any += dr_tracer_intersect_opaque(tracer, &ray, &o);
        any += dr_tracer_occluded_opaque(tracer, &ray);
        any += dr_tracer_droplet_occluded(tracer, &ray, NULL);
    }
    th_measure_le("empty scene: hits over 1000 rays x 4 queries", any, 0);
    dr_tracer_stats s;
    dr_tracer_get_stats(tracer, &s);
    th_check(s.droplet_count == 0 && s.mesh_count == 0 && s.triangle_count == 0,
             "empty scene stats counts");
    dr_tracer_destroy(tracer);
}

/* The same scene built at three qualities (and on a one-thread device): the
 * double-precision answers must not depend on the BVH's shape. */
static void check_qualities(void)
{
    enum { N = 3000, RAYS = 3000, K = 6 };
    th_rng rng = th_rng_seeded(321);
    dr_droplet *drops = malloc(N * sizeof *drops);
    for (int i = 0; i < N; i++)
        drops[i] = (dr_droplet){{8 * th_uniform(&rng) - 4, 8 * th_uniform(&rng) - 4,
                                 8 * th_uniform(&rng) - 4},
                                0.05 + 0.3 * th_uniform(&rng)};
    dr_tracer *tracers[4] = {0};
    const dr_build_quality q[4] = {DR_BUILD_QUALITY_LOW, DR_BUILD_QUALITY_MEDIUM,
                                   DR_BUILD_QUALITY_HIGH, DR_BUILD_QUALITY_DEFAULT};
    for (int k = 0; k < 4; k++) {
        dr_tracer_desc desc = {0};
        desc.droplets = drops;
        desc.droplet_count = N;
        desc.build_quality = q[k];
        desc.embree_config = k == 3 ? "threads=1" : NULL;
        dr_error err;
        th_check(dr_tracer_create(&desc, &tracers[k], &err) == DR_OK, "quality %d: %s",
                 (int)q[k], err.message);
        if (tracers[k] == NULL)
            return;
        dr_tracer_stats s;
        dr_tracer_get_stats(tracers[k], &s);
        printf("quality %d: build %.4f s, Embree %lld bytes (peak %lld), %.1f bytes/droplet\n",
               (int)q[k], s.build_seconds, s.embree_bytes, s.embree_peak_bytes,
               (double)s.embree_bytes / N);
        th_check(s.droplet_count == N, "stats droplet_count %zu", s.droplet_count);
        th_check(s.embree_bytes > 16 * N && s.embree_peak_bytes >= s.embree_bytes,
                 "memory monitor: %lld bytes, peak %lld", s.embree_bytes, s.embree_peak_bytes);
        th_check(s.build_seconds >= 0.0 && s.build_seconds < 30.0, "build_seconds %g",
                 s.build_seconds);
    }
    int differ = 0, layers = 0;
    for (int i = 0; i < RAYS; i++) {
        dr_vec3 u = ref_random_unit(&rng);
        dr_ray ray = {{10 * th_uniform(&rng) - 5, 10 * th_uniform(&rng) - 5, -8},
                      ref_normalize((dr_vec3){u.x, u.y, u.z + 2.0}), 0.0, INFINITY};
        dr_droplet_hit h[4][K];
        int n[4];
        for (int k = 0; k < 4; k++)
            n[k] = dr_tracer_droplet_layers(tracers[k], &ray, NULL, K, h[k]);
        layers += n[0];
        for (int k = 1; k < 4; k++)
            differ += n[k] != n[0] || memcmp(h[k], h[0], (size_t)n[0] * sizeof h[0][0]) != 0;
    }
    printf("build qualities: %d layers over %d rays\n", layers, RAYS);
    th_check(layers > RAYS, "too few layers (%d) to compare", layers);
    th_measure_le("rays whose layers depend on the build quality", differ, 0);
    for (int k = 0; k < 4; k++)
        dr_tracer_destroy(tracers[k]);
    free(drops);
}

int main(void)
{
    check_invalid_droplets();
    check_invalid_meshes();
    check_empty();
    check_qualities();
    return th_finish("trace_create");
}
