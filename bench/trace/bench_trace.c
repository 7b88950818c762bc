/* bench_trace.c — the droplet tracer against Embree's native float spheres,
 * and what each memory choice of the tracer costs.
 *
 * How to run (built with the project, never by `meson test`):
 *
 *     ninja -C build bench/trace/bench_trace
 *     ./build/bench/trace/bench_trace [--max-n N] [--rays R] [--repeats K] [--quick]
 *                                     [--csv FILE]
 *
 * For N = 10^3, 10^4, 10^5, 10^6 (up to --max-n, default 10^6) random
 * droplets in a unit cube (radius 0.25·N^(-1/3): about 6.5% of the volume
 * filled at every N), it measures
 *
 *  - the BVH build time and the bytes Embree holds per droplet, for the
 *    dropref tracer (one user geometry, double-precision callbacks) and for
 *    one Embree RTC_GEOMETRY_TYPE_SPHERE_POINT geometry (float);
 *  - rays per second on one thread for R primary-like rays (default 2·10^5:
 *    a pinhole camera 3 units in front of the cube, jittered over a 25°
 *    field of view): dropref nearest hit (K = 1) and 4 layers, native
 *    nearest hit;
 *  - the native float hit position p = o_f + t_f·d_f against dropref's
 *    double hit on the same droplet: max and median of |p − p_ref| / r; and
 *    how many rays the two disagree on (hit/miss or droplet).
 *
 *  - the memory choices of dr_tracer_desc (a copy of the droplets or the
 *    caller's array borrowed; Embree's compact scene flag; build quality
 *    low / medium / high; droplets per Embree primitive): bytes per droplet
 *    (Embree's + the tracer's own copy + the cluster order's 4 bytes),
 *    build time and rays per second, each as a ratio to the first row in
 *    the same run.
 *
 * Every rate is the median of K timed passes over the rays (--repeats,
 * default 3; the dropref and native passes of a row interleaved); the CSV
 * also has each rate's min and max (variant names quoted: they hold commas). Builds use
 * Embree's default thread count; the default run takes a few minutes on two
 * cores, --quick (N ≤ 10^5, 5·10^4 rays) well under one. Prints markdown
 * tables; --csv FILE also writes every row as CSV (the speed–accuracy
 * report, bench/report, reads it).
 */
#include <embree3/rtcore.h>
#include <math.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "dropref/dr_trace.h"

static double now_seconds(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* splitmix64: reproducible scenes and rays */
static double next_uniform(unsigned long long *state)
{
    unsigned long long x = (*state += 0x9E3779B97F4A7C15ull);
    x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
    x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
    x ^= x >> 31;
    return (double)(x >> 11) * 0x1.0p-53;
}

static int compare_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* A rate measured over several timed passes. */
typedef struct rate {
    double median, min, max;
} rate;

enum { MAX_REPEATS = 15 };

/* Mrays/s of `seconds` per pass for `rays` rays: median, min, max. */
static rate rate_of(const double *seconds, int passes, size_t rays)
{
    double r[MAX_REPEATS];
    for (int i = 0; i < passes; i++)
        r[i] = (double)rays / seconds[i] * 1e-6;
    qsort(r, (size_t)passes, sizeof r[0], compare_double);
    rate out = {passes % 2 ? r[passes / 2] : 0.5 * (r[passes / 2 - 1] + r[passes / 2]), r[0],
                r[passes - 1]};
    return out;
}

typedef struct native_memory {
    atomic_llong bytes;
} native_memory;

static bool count_native_bytes(void *user, ssize_t bytes, bool post)
{
    native_memory *m = user;
    (void)post;
    atomic_fetch_add(&m->bytes, (long long)bytes);
    return true;
}

typedef struct native_scene {
    RTCDevice device;
    RTCScene scene;
    native_memory memory;
    double build_seconds;
} native_scene;

static int native_build(native_scene *ns, const dr_droplet *drops, size_t n)
{
    atomic_init(&ns->memory.bytes, 0);
    ns->device = rtcNewDevice(NULL);
    if (ns->device == NULL)
        return 0;
    rtcSetDeviceMemoryMonitorFunction(ns->device, count_native_bytes, &ns->memory);
    ns->scene = rtcNewScene(ns->device);
    RTCGeometry g = rtcNewGeometry(ns->device, RTC_GEOMETRY_TYPE_SPHERE_POINT);
    float *v = rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4,
                                       4 * sizeof(float), n);
    if (v == NULL)
        return 0;
    for (size_t i = 0; i < n; i++) {
        v[4 * i + 0] = (float)drops[i].center.x;
        v[4 * i + 1] = (float)drops[i].center.y;
        v[4 * i + 2] = (float)drops[i].center.z;
        v[4 * i + 3] = (float)drops[i].radius;
    }
    rtcCommitGeometry(g);
    rtcAttachGeometry(ns->scene, g);
    rtcReleaseGeometry(g);
    double t0 = now_seconds();
    rtcCommitScene(ns->scene);
    ns->build_seconds = now_seconds() - t0;
    return rtcGetDeviceError(ns->device) == RTC_ERROR_NONE;
}

static void native_release(native_scene *ns)
{
    if (ns->scene != NULL)
        rtcReleaseScene(ns->scene);
    if (ns->device != NULL)
        rtcReleaseDevice(ns->device);
}

/* The native nearest hit: droplet index (or −1) and the float hit point. */
static int native_trace(const native_scene *ns, const dr_ray *ray, dr_vec3 *point)
{
    struct RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    struct RTCRayHit rh;
    rh.ray.org_x = (float)ray->origin.x;
    rh.ray.org_y = (float)ray->origin.y;
    rh.ray.org_z = (float)ray->origin.z;
    rh.ray.dir_x = (float)ray->dir.x;
    rh.ray.dir_y = (float)ray->dir.y;
    rh.ray.dir_z = (float)ray->dir.z;
    rh.ray.tnear = 0.0f;
    rh.ray.tfar = INFINITY;
    rh.ray.time = 0.0f;
    rh.ray.mask = 0xFFFFFFFFu;
    rh.ray.id = 0;
    rh.ray.flags = 0;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(ns->scene, &context, &rh);
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID)
        return -1;
    /* what a float user gets: o_f + t_f·d_f (evaluated exactly in double) */
    point->x = (double)rh.ray.org_x + (double)rh.ray.tfar * (double)rh.ray.dir_x;
    point->y = (double)rh.ray.org_y + (double)rh.ray.tfar * (double)rh.ray.dir_y;
    point->z = (double)rh.ray.org_z + (double)rh.ray.tfar * (double)rh.ray.dir_z;
    return (int)rh.hit.primID;
}

static dr_ray *camera_rays(size_t count, unsigned long long *rng)
{
    dr_ray *rays = malloc(count * sizeof *rays);
    double half = tan(12.5 * atan(1.0) / 45.0);
    for (size_t i = 0; i < count; i++) {
        double x = (2.0 * next_uniform(rng) - 1.0) * half;
        double y = (2.0 * next_uniform(rng) - 1.0) * half;
        double len = sqrt(x * x + y * y + 1.0);
        rays[i] = (dr_ray){{0.0, 0.0, 3.0}, {x / len, y / len, -1.0 / len}, 0.0, INFINITY};
    }
    return rays;
}

typedef struct config {
    const char *name;
    int borrow, compact, cluster;
    dr_build_quality quality;
} config;

static const config configs[] = {
    {"copy, 1 per primitive", 0, 0, 1, DR_BUILD_QUALITY_DEFAULT},
    {"borrow", 1, 0, 1, DR_BUILD_QUALITY_DEFAULT},
    {"borrow + compact", 1, 1, 1, DR_BUILD_QUALITY_DEFAULT},
    {"borrow + low quality", 1, 0, 1, DR_BUILD_QUALITY_LOW},
    {"borrow + high quality", 1, 0, 1, DR_BUILD_QUALITY_HIGH},
    {"borrow + clusters of 2", 1, 0, 2, DR_BUILD_QUALITY_DEFAULT},
    {"borrow + clusters of 4", 1, 0, 4, DR_BUILD_QUALITY_DEFAULT},
    {"borrow + clusters of 4 + compact", 1, 1, 4, DR_BUILD_QUALITY_DEFAULT},
    {"borrow + clusters of 8", 1, 0, 8, DR_BUILD_QUALITY_DEFAULT},
    {"borrow + clusters of 16", 1, 0, 16, DR_BUILD_QUALITY_DEFAULT},
};
enum { CONFIG_COUNT = sizeof configs / sizeof configs[0] };

typedef struct measured {
    double build_s, bytes_per_droplet;
    rate k1, k4;
} measured;

static int repeats = 3;

static int measure_config(const config *c, const dr_droplet *drops, size_t n, const dr_ray *rays,
                          size_t ray_count, measured *m)
{
    dr_tracer_desc desc = {0};
    desc.droplets = drops;
    desc.droplet_count = n;
    desc.borrow_droplets = c->borrow;
    desc.compact = c->compact;
    desc.cluster = c->cluster;
    desc.build_quality = c->quality;
    dr_tracer *tracer = NULL;
    dr_error err;
    if (dr_tracer_create(&desc, &tracer, &err) != DR_OK) {
        fprintf(stderr, "dr_tracer_create (%s): %s\n", c->name, err.message);
        return 0;
    }
    dr_tracer_stats stats;
    dr_tracer_get_stats(tracer, &stats);
    dr_droplet_hit hits[4];
    long long sum = 0;
    for (size_t i = 0; i < ray_count && i < 20000; i++)
        sum += dr_tracer_droplet_layers(tracer, &rays[i], NULL, 1, hits);
    double k1[MAX_REPEATS], k4[MAX_REPEATS];
    for (int r = 0; r < repeats; r++) {
        double t0 = now_seconds();
        for (size_t i = 0; i < ray_count; i++)
            sum += dr_tracer_droplet_layers(tracer, &rays[i], NULL, 1, hits);
        k1[r] = now_seconds() - t0;
        t0 = now_seconds();
        for (size_t i = 0; i < ray_count; i++)
            sum += dr_tracer_droplet_layers(tracer, &rays[i], NULL, 4, hits);
        k4[r] = now_seconds() - t0;
    }
    (void)sum;
    m->build_s = stats.build_seconds;
    m->bytes_per_droplet =
        ((double)stats.embree_bytes + (c->borrow ? 0.0 : (double)(n * sizeof(dr_droplet))) +
         (c->cluster > 1 ? (double)(n * sizeof(uint32_t)) : 0.0)) /
        (double)n;
    m->k1 = rate_of(k1, repeats, ray_count);
    m->k4 = rate_of(k4, repeats, ray_count);
    dr_tracer_destroy(tracer);
    return 1;
}

static dr_droplet *random_droplets(size_t n, unsigned long long *rng, double *radius)
{
    dr_droplet *drops = malloc(n * sizeof *drops);
    *radius = 0.25 / cbrt((double)n);
    for (size_t i = 0; drops && i < n; i++)
        drops[i] = (dr_droplet){{next_uniform(rng) - 0.5, next_uniform(rng) - 0.5,
                                 next_uniform(rng) - 0.5},
                                *radius};
    return drops;
}

static int memory_table(size_t max_n, const dr_ray *rays, size_t ray_count, FILE *csv)
{
    printf("\nMemory choices (dr_tracer_desc): bytes per droplet = Embree's + the tracer's "
           "copy (32 B unless borrowed) + the cluster order (4 B with clusters); ratios to the "
           "first row of the same N\n\n");
    printf("| N | choice | B/droplet | build s | Mrays/s K=1 | Mrays/s K=4 | speed K=1 / "
           "first | memory / first |\n|---|---|---|---|---|---|---|---|\n");
    unsigned long long rng = 777;
    for (size_t n = 1000; n <= max_n; n *= 10) {
        double radius;
        dr_droplet *drops = random_droplets(n, &rng, &radius);
        if (!drops)
            return 0;
        measured base = {0};
        for (int k = 0; k < CONFIG_COUNT; k++) {
            measured m;
            if (!measure_config(&configs[k], drops, n, rays, ray_count, &m)) {
                free(drops);
                return 0;
            }
            if (k == 0)
                base = m;
            printf("| 10^%d | %s | %.1f | %.4f | %.2f | %.2f | %.3f | %.3f |\n",
                   (int)lround(log10((double)n)), configs[k].name, m.bytes_per_droplet,
                   m.build_s, m.k1.median, m.k4.median, m.k1.median / base.k1.median,
                   m.bytes_per_droplet / base.bytes_per_droplet);
            if (csv)
                fprintf(csv, "memory,%zu,\"%s\",%.3f,%.6f,%.4f,%.4f,,,,%.4f,%.4f,%.4f,%.4f\n", n,
                        configs[k].name, m.bytes_per_droplet, m.build_s, m.k1.median,
                        m.k4.median, m.k1.min, m.k1.max, m.k4.min, m.k4.max);
            fflush(stdout);
        }
        free(drops);
    }
    return 1;
}

int main(int argc, char **argv)
{
    size_t max_n = 1000000, ray_count = 200000;
    const char *csv_path = NULL;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--max-n") == 0 && i + 1 < argc)
            max_n = (size_t)strtod(argv[++i], NULL);
        else if (strcmp(argv[i], "--rays") == 0 && i + 1 < argc)
            ray_count = (size_t)strtod(argv[++i], NULL);
        else if (strcmp(argv[i], "--repeats") == 0 && i + 1 < argc)
            repeats = atoi(argv[++i]);
        else if (strcmp(argv[i], "--quick") == 0) {
            max_n = 100000;
            ray_count = 50000;
        } else if (strcmp(argv[i], "--csv") == 0 && i + 1 < argc)
            csv_path = argv[++i];
        else {
            fprintf(stderr,
                    "usage: %s [--max-n N] [--rays R] [--repeats K] [--quick] [--csv FILE]\n",
                    argv[0]);
            return 2;
        }
    }
    if (ray_count == 0) {
        fprintf(stderr, "bench_trace: --rays must be > 0\n");
        return 2;
    }
    if (repeats < 1 || repeats > MAX_REPEATS) {
        fprintf(stderr, "bench_trace: --repeats must be in [1, %d]\n", MAX_REPEATS);
        return 2;
    }
    FILE *csv = NULL;
    if (csv_path && !(csv = fopen(csv_path, "w"))) {
        fprintf(stderr, "bench_trace: cannot write %s\n", csv_path);
        return 1;
    }
    if (csv)
        fprintf(csv, "table,n,variant,bytes_per_droplet,build_s,mrays_k1,mrays_k4,"
                     "native_pos_err_max_r,native_pos_err_median_r,disagreeing,"
                     "mrays_k1_min,mrays_k1_max,mrays_k4_min,mrays_k4_max\n");
    unsigned long long rng = 12345;
    dr_ray *rays = camera_rays(ray_count, &rng);
    double *errors = malloc(ray_count * sizeof *errors);
    printf("Embree %s; %zu primary-like rays per N, queries on 1 thread, rates the median "
           "of %d passes\n\n",
           RTC_VERSION_STRING, ray_count, repeats);
    printf("| N | build s (dropref) | build s (native) | Embree B/droplet (dropref) | "
           "Embree B/droplet (native) | Mrays/s dropref K=1 | Mrays/s dropref K=4 | "
           "Mrays/s native | native/dropref | native pos. err max (×r) | median (×r) | "
           "disagreeing rays |\n");
    printf("|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    for (size_t n = 1000; n <= max_n; n *= 10) {
        double radius;
        dr_droplet *drops = random_droplets(n, &rng, &radius);
        dr_tracer_desc desc = {0};
        desc.droplets = drops;
        desc.droplet_count = n;
        dr_tracer *tracer = NULL;
        dr_error err;
        if (dr_tracer_create(&desc, &tracer, &err) != DR_OK) {
            fprintf(stderr, "dr_tracer_create: %s\n", err.message);
            return 1;
        }
        dr_tracer_stats stats;
        dr_tracer_get_stats(tracer, &stats);
        native_scene ns = {0};
        if (!native_build(&ns, drops, n)) {
            fprintf(stderr, "native Embree sphere scene failed\n");
            return 1;
        }

        dr_droplet_hit *nearest = malloc(ray_count * sizeof *nearest);
        int *got = malloc(ray_count * sizeof *got);
        dr_vec3 warm_point;
        /* warm caches and pages for both before timing either */
        for (size_t i = 0; i < ray_count && i < 20000; i++) {
            got[i] = dr_tracer_droplet_layers(tracer, &rays[i], NULL, 1, &nearest[i]);
            (void)native_trace(&ns, &rays[i], &warm_point);
        }
        int *native_prim = malloc(ray_count * sizeof *native_prim);
        dr_vec3 *native_point = malloc(ray_count * sizeof *native_point);
        dr_droplet_hit layers[4];
        long long layer_sum = 0;
        double k1[MAX_REPEATS], k4[MAX_REPEATS], kn[MAX_REPEATS];
        for (int r = 0; r < repeats; r++) {
            double t0 = now_seconds();
            for (size_t i = 0; i < ray_count; i++)
                got[i] = dr_tracer_droplet_layers(tracer, &rays[i], NULL, 1, &nearest[i]);
            k1[r] = now_seconds() - t0;
            t0 = now_seconds();
            for (size_t i = 0; i < ray_count; i++)
                layer_sum += dr_tracer_droplet_layers(tracer, &rays[i], NULL, 4, layers);
            k4[r] = now_seconds() - t0;
            t0 = now_seconds();
            for (size_t i = 0; i < ray_count; i++)
                native_prim[i] = native_trace(&ns, &rays[i], &native_point[i]);
            kn[r] = now_seconds() - t0;
        }

        size_t compared = 0, disagree = 0;
        for (size_t i = 0; i < ray_count; i++) {
            if ((native_prim[i] >= 0) != (got[i] > 0) ||
                (got[i] && (uint32_t)native_prim[i] != nearest[i].droplet)) {
                disagree++;
                continue;
            }
            if (!got[i])
                continue;
            dr_vec3 p = native_point[i], q = nearest[i].point;
            double dx = p.x - q.x, dy = p.y - q.y, dz = p.z - q.z;
            errors[compared++] = sqrt(dx * dx + dy * dy + dz * dz) / radius;
        }
        qsort(errors, compared, sizeof *errors, compare_double);
        double err_max = compared ? errors[compared - 1] : 0.0;
        double err_median = compared ? errors[compared / 2] : 0.0;
        rate rate_k1 = rate_of(k1, repeats, ray_count);
        rate rate_k4 = rate_of(k4, repeats, ray_count);
        rate rate_native = rate_of(kn, repeats, ray_count);
        printf("| 10^%d | %.4f | %.4f | %.1f | %.1f | %.2f | %.2f | %.2f | %.2f | %.2e | %.2e | "
               "%zu of %zu |\n",
               (int)lround(log10((double)n)), stats.build_seconds, ns.build_seconds,
               (double)stats.embree_bytes / (double)n,
               (double)atomic_load(&ns.memory.bytes) / (double)n, rate_k1.median,
               rate_k4.median, rate_native.median, rate_native.median / rate_k1.median, err_max,
               err_median, disagree, ray_count);
        if (csv) {
            fprintf(csv,
                    "native,%zu,\"dropref user geometry (double)\",%.3f,%.6f,%.4f,%.4f,0,0,0,"
                    "%.4f,%.4f,%.4f,%.4f\n",
                    n, (double)stats.embree_bytes / (double)n, stats.build_seconds,
                    rate_k1.median, rate_k4.median, rate_k1.min, rate_k1.max, rate_k4.min,
                    rate_k4.max);
            fprintf(csv,
                    "native,%zu,\"Embree native spheres (float)\",%.3f,%.6f,%.4f,,%.4g,%.4g,%zu,"
                    "%.4f,%.4f,,\n",
                    n, (double)atomic_load(&ns.memory.bytes) / (double)n, ns.build_seconds,
                    rate_native.median, err_max, err_median, disagree, rate_native.min,
                    rate_native.max);
        }
        fflush(stdout);
        (void)layer_sum;
        free(native_prim);
        free(native_point);
        free(nearest);
        free(got);
        native_release(&ns);
        dr_tracer_destroy(tracer);
        free(drops);
    }
    free(errors);
    int ok = memory_table(max_n, rays, ray_count, csv);
    free(rays);
    if (csv)
        fclose(csv);
    return ok ? 0 : 1;
}
