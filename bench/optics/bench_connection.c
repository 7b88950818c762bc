/* bench_connection.c — solves per second of the sun connections
 * (docs/model.md §13): dr_connect_external at near points (1–8 radii: the
 * physical backend's opaque shading points within the connection reach) and
 * far points (10²–10⁶ radii, log-uniform: a camera), for every order −1 … 7,
 * and dr_connect_direction (a camera at infinity). Random light directions
 * and point directions, n uniform in [1.33, 1.63]. Each row is the median
 * over repeats of the whole batch; the paths found are folded into a
 * volatile sink so no call is dropped. Build with -DBENCH_NO_DIRECTION to
 * time a library without dr_connect_direction (a baseline). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "bench_connection.h"
#include "dropref/dr_optics.h"

enum { FULL_BATCH = 8192, QUICK_BATCH = 1024, REPEATS = 7, ORDERS = 9 };

static volatile double sink;

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static unsigned long long mix64(unsigned long long *s)
{
    unsigned long long x = (*s += 0x9E3779B97F4A7C15ull);
    x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
    x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
    return x ^ (x >> 31);
}

static double uniform(unsigned long long *s) { return (double)(mix64(s) >> 11) * 0x1.0p-53; }

static dr_vec3 random_dir(unsigned long long *s)
{
    double z = 2 * uniform(s) - 1, az = 6.283185307179586 * uniform(s);
    double r = sqrt(fmax(0, 1 - z * z));
    dr_vec3 v = {r * cos(az), r * sin(az), z};
    return v;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

typedef struct batch {
    int size;
    double *n;
    dr_vec3 *light, *point;
} batch;

/* Points at distances [lo, hi] (log-uniform when log_spaced). */
static void fill(batch *b, double lo, double hi, int log_spaced, unsigned long long seed)
{
    unsigned long long s = seed;
    for (int i = 0; i < b->size; i++) {
        b->n[i] = 1.33 + 0.3 * uniform(&s);
        b->light[i] = random_dir(&s);
        dr_vec3 u = random_dir(&s);
        double t = uniform(&s);
        double d = log_spaced ? lo * pow(hi / lo, t) : lo + (hi - lo) * t;
        b->point[i].x = d * u.x;
        b->point[i].y = d * u.y;
        b->point[i].z = d * u.z;
    }
}

/* Median seconds per solve; *paths the paths found per solve. */
static double time_external(const batch *b, int order, double *paths)
{
    double times[REPEATS];
    long found = 0;
    for (int r = 0; r < REPEATS; r++) {
        double acc = 0, t0 = now_s();
        found = 0;
        for (int i = 0; i < b->size; i++) {
            dr_connection_result c = dr_connect_external(b->n[i], b->light[i], b->point[i], order);
            found += c.count;
            acc += c.count ? c.paths[0].jacobian : 0.0;
        }
        times[r] = (now_s() - t0) / b->size;
        sink = acc;
    }
    qsort(times, REPEATS, sizeof times[0], cmp_double);
    *paths = (double)found / b->size;
    return times[REPEATS / 2];
}

#ifndef BENCH_NO_DIRECTION
static double time_direction(const batch *b, int order, double *paths)
{
    double times[REPEATS];
    long found = 0;
    for (int r = 0; r < REPEATS; r++) {
        double acc = 0, t0 = now_s();
        found = 0;
        for (int i = 0; i < b->size; i++) {
            dr_connection_result c = dr_connect_direction(b->n[i], b->light[i], b->point[i], order);
            found += c.count;
            acc += c.count ? c.paths[0].jacobian : 0.0;
        }
        times[r] = (now_s() - t0) / b->size;
        sink = acc;
    }
    qsort(times, REPEATS, sizeof times[0], cmp_double);
    *paths = (double)found / b->size;
    return times[REPEATS / 2];
}
#endif

void bench_connection(int quick)
{
    int size = quick ? QUICK_BATCH : FULL_BATCH;
    batch near = {size, malloc(size * sizeof(double)), malloc(size * sizeof(dr_vec3)),
                  malloc(size * sizeof(dr_vec3))};
    batch far = {size, malloc(size * sizeof(double)), malloc(size * sizeof(dr_vec3)),
                 malloc(size * sizeof(dr_vec3))};
    if (!near.n || !near.light || !near.point || !far.n || !far.light || !far.point) {
        fprintf(stderr, "bench_optics: out of memory\n");
        exit(1);
    }
    fill(&near, 1.0, 8.0, 0, 2024);
    fill(&far, 1e2, 1e6, 1, 4048);
    printf("## sun connections (docs/model.md §13)\n\n");
    printf("| order | near: solves/s | near: paths/solve | far: solves/s | far: paths/solve "
#ifndef BENCH_NO_DIRECTION
           "| direction: solves/s | direction: paths/solve "
#endif
           "|\n|---:|---:|---:|---:|---:|"
#ifndef BENCH_NO_DIRECTION
           "---:|---:|"
#endif
           "\n");
    double near_all = 0, far_all = 0;
    for (int k = -1; k < ORDERS - 1; k++) {
        double pn, pf;
        double tn = time_external(&near, k, &pn), tf = time_external(&far, k, &pf);
        near_all += tn;
        far_all += tf;
        printf("| %d | %.0f | %.3f | %.0f | %.3f ", k, 1.0 / tn, pn, 1.0 / tf, pf);
#ifndef BENCH_NO_DIRECTION
        double pd, td = time_direction(&far, k, &pd);
        printf("| %.0f | %.3f ", 1.0 / td, pd);
#endif
        printf("|\n");
    }
    printf("| all −1…7 (one solve each) | %.0f | | %.0f | |\n", 1.0 / near_all, 1.0 / far_all);
    printf("\n(%d points per set, median of %d repeats; near: distance uniform in [1, 8] "
           "radii, far: log-uniform in [1e2, 1e6]; direction: the far set's directions)\n",
           size, REPEATS);
    free(near.n), free(near.light), free(near.point);
    free(far.n), free(far.light), free(far.point);
}
