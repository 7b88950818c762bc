/* bench_optics.c — time per call of the optics kernels, and the accuracy of
 * the entry solve after a fixed number of Newton steps.
 *
 * Run:
 *   ninja -C build bench/optics/bench_optics && ./build/bench/optics/bench_optics
 *
 * Each kernel runs over a pre-generated batch of random inputs; the time per
 * call is the median of several repeats of the whole batch. Every result is
 * folded into a volatile sink so the compiler cannot drop the calls. The
 * accuracy table compares dr_entry_solve after 1–4 iterations with its own
 * DR_ENTRY_EXACT result (same path count required; t errors of matching
 * paths) over 10^5 random (L, m) with L·m ≥ 0. Output is markdown.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "dropref/dr_optics.h"
#include "bench_connection.h"

enum { BATCH = 4096, REPEATS = 9, ACCURACY_CASES = 100000 };

static volatile double sink;

static double now_ns(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec * 1e9 + (double)ts.tv_nsec;
}

/* splitmix64, one stream per bench */
static unsigned long long mix64(unsigned long long *s)
{
    unsigned long long x = (*s += 0x9E3779B97F4A7C15ull);
    x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
    x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
    return x ^ (x >> 31);
}

static double uniform(unsigned long long *s)
{
    return (double)(mix64(s) >> 11) * 0x1.0p-53;
}

static dr_vec3 random_dir(unsigned long long *s)
{
    double z = 2 * uniform(s) - 1, az = 6.283185307179586 * uniform(s);
    double r = sqrt(fmax(0, 1 - z * z));
    dr_vec3 v = {r * cos(az), r * sin(az), z};
    return v;
}

static double dot3(dr_vec3 a, dr_vec3 b)
{
    return a.x * b.x + a.y * b.y + a.z * b.z;
}

typedef struct inputs {
    double n[BATCH], u[BATCH], v[BATCH], c[BATCH];
    dr_vec3 a[BATCH], b[BATCH], w[BATCH];
    dr_vec3 lit[BATCH]; /* m in the band ξ ∈ [70°, 90°] where paths exist */
    dr_lod_desc lod[BATCH];
} inputs;

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* The median over REPEATS of (batch time / BATCH). */
#define TIME_KERNEL(result, ...)                                               \
    do {                                                                       \
        double times_[REPEATS];                                                \
        for (int r_ = 0; r_ < REPEATS; r_++) {                                 \
            double acc_ = 0, t0_ = now_ns();                                   \
            for (int i = 0; i < BATCH; i++) {                                  \
                __VA_ARGS__;                                                        \
            }                                                                  \
            times_[r_] = (now_ns() - t0_) / BATCH;                             \
            sink = acc_;                                                       \
        }                                                                      \
        qsort(times_, REPEATS, sizeof(double), cmp_double);                    \
        (result) = times_[REPEATS / 2];                                        \
    } while (0)

static void fill_inputs(inputs *in)
{
    unsigned long long s = 12345;
    for (int i = 0; i < BATCH; i++) {
        in->n[i] = 1.33 + 0.3 * uniform(&s);
        in->u[i] = uniform(&s);
        in->v[i] = uniform(&s);
        in->c[i] = uniform(&s);
        in->a[i] = random_dir(&s);
        /* b with a·b ≥ 0, spread over the hemisphere */
        in->b[i] = random_dir(&s);
        if (dot3(in->a[i], in->b[i]) < 0)
            in->b[i].x = -in->b[i].x, in->b[i].y = -in->b[i].y,
            in->b[i].z = -in->b[i].z;
        in->w[i] = random_dir(&s);
        {
            dr_vec3 L = in->a[i], r = random_dir(&s);
            double d0 = dot3(r, L);
            dr_vec3 x = {r.x - d0 * L.x, r.y - d0 * L.y, r.z - d0 * L.z};
            double xl = sqrt(dot3(x, x));
            double xi = (70 + 20 * uniform(&s)) * 0.017453292519943295;
            dr_vec3 m = {sin(xi) * L.x + cos(xi) * x.x / xl,
                         sin(xi) * L.y + cos(xi) * x.y / xl,
                         sin(xi) * L.z + cos(xi) * x.z / xl};
            in->lit[i] = m;
        }
        dr_lod_desc d;
        memset(&d, 0, sizeof d);
        d.radius = 0.001 + 0.1 * uniform(&s);
        d.distance = 1 + 50 * uniform(&s);
        d.width = 1920, d.height = 1080;
        d.sx = 1.7, d.sy = 3.0;
        d.dp = 0.5;
        d.cap = 64;
        in->lod[i] = d;
    }
}

static void bench_timing(const inputs *in)
{
    printf("| kernel | ns / call |\n|---|---:|\n");
    double t;
    TIME_KERNEL(t, {
        dr_lod out;
        if (dr_lod_compute(&in->lod[i], &out, NULL) == DR_OK)
            acc_ += out.alpha + out.level;
    });
    printf("| dr_lod_compute | %.1f |\n", t);
    TIME_KERNEL(t, {
        dr_vec3 o = dr_hemisphere_offset(in->u[i], in->v[i], 1.0);
        acc_ += o.x + o.y + o.z;
    });
    printf("| dr_hemisphere_offset | %.1f |\n", t);
    TIME_KERNEL(t, {
        dr_vec3 nrm = in->a[i], d = in->w[i];
        if (dot3(d, nrm) > 0)
            d.x = -d.x, d.y = -d.y, d.z = -d.z;
        dr_view_chord ch = dr_view_refract(in->n[i], d, nrm);
        acc_ += ch.chord + ch.exit_dir.x;
    });
    printf("| dr_view_refract | %.1f |\n", t);
    TIME_KERNEL(t, {
        dr_fresnel f = dr_fresnel_unpolarized(in->n[i], in->c[i],
                                              DR_FROM_OUTSIDE);
        acc_ += f.t;
    });
    printf("| dr_fresnel_unpolarized | %.1f |\n", t);
    static const int its[5] = {1, 2, 3, 4, DR_ENTRY_EXACT};
    for (int k = 0; k < 5; k++) {
        int it = its[k];
        TIME_KERNEL(t, {
            dr_entry_result r = dr_entry_solve(in->n[i], in->a[i], in->b[i], it);
            acc_ += r.count ? r.paths[0].t : 0;
        });
        if (it == DR_ENTRY_EXACT)
            printf("| dr_entry_solve (exact) | %.1f |\n", t);
        else
            printf("| dr_entry_solve (%d iteration%s) | %.1f |\n", it,
                   it == 1 ? "" : "s", t);
    }
    for (int k = 0; k < 5; k++) {
        int it = its[k];
        TIME_KERNEL(t, {
            dr_entry_result r =
                dr_entry_solve(in->n[i], in->a[i], in->lit[i], it);
            acc_ += r.count ? r.paths[0].t : 0;
        });
        if (it == DR_ENTRY_EXACT)
            printf("| dr_entry_solve (exact), lit band | %.1f |\n", t);
        else
            printf("| dr_entry_solve (%d iteration%s), lit band | %.1f |\n",
                   it, it == 1 ? "" : "s", t);
    }
    TIME_KERNEL(t, {
        acc_ += dr_specular_lobe(in->a[i], in->b[i], in->w[i], 0.2);
    });
    printf("| dr_specular_lobe | %.1f |\n", t);
    TIME_KERNEL(t, {
        dr_factors f = dr_table1((dr_surface)(i & 1), (dr_arrival)((i >> 1) & 1),
                                 in->u[i], in->v[i]);
        acc_ += f.diffuse + f.specular;
    });
    printf("| dr_table1 | %.1f |\n", t);
    TIME_KERNEL(t, { acc_ += dr_beer(in->u[i], 2 * in->v[i]); });
    printf("| dr_beer | %.1f |\n", t);
    printf("\n(%d calls per repeat, median of %d repeats; entry solve over "
           "random L, m with L.m >= 0 (mostly unlit) and over the lit band "
           "xi in [70, 90] deg, n in [1.33, 1.63])\n\n",
           BATCH, REPEATS);
}

static void bench_accuracy(void)
{
    static const double ns[2] = {1.33, 1.5};
    static double err[4][4 * ACCURACY_CASES];
    printf("| n | iterations | paths | max abs t error | median abs t error "
           "| count differs |\n|---|---:|---:|---:|---:|---:|\n");
    for (int in = 0; in < 2; in++) {
        double n = ns[in];
        unsigned long long s = 777 + (unsigned long long)in;
        long count[4] = {0, 0, 0, 0}, differs[4] = {0, 0, 0, 0};
        for (int c = 0; c < ACCURACY_CASES; c++) {
            dr_vec3 L = random_dir(&s), m = random_dir(&s);
            if (dot3(L, m) < 0)
                m.x = -m.x, m.y = -m.y, m.z = -m.z;
            dr_entry_result ex = dr_entry_solve(n, L, m, DR_ENTRY_EXACT);
            for (int k = 0; k < 4; k++) {
                dr_entry_result r = dr_entry_solve(n, L, m, k + 1);
                if (r.count != ex.count) {
                    differs[k]++;
                    continue;
                }
                for (int j = 0; j < r.count; j++)
                    err[k][count[k]++] = fabs(r.paths[j].t - ex.paths[j].t);
            }
        }
        for (int k = 0; k < 4; k++) {
            qsort(err[k], (size_t)count[k], sizeof(double), cmp_double);
            double mx = count[k] ? err[k][count[k] - 1] : 0;
            double med = count[k] ? err[k][count[k] / 2] : 0;
            printf("| %.2f | %d | %ld | %.3g | %.3g | %ld |\n", n, k + 1,
                   count[k], mx, med, differs[k]);
        }
    }
    printf("\n(%d random cases per n, L.m >= 0; errors against "
           "DR_ENTRY_EXACT, paths paired in t order)\n",
           ACCURACY_CASES);
}

int main(int argc, char **argv)
{
    int connection = 0, quick = 0;
    for (int a = 1; a < argc; a++) {
        if (strcmp(argv[a], "--connection") == 0)
            connection = 1;
        else if (strcmp(argv[a], "--quick") == 0)
            quick = 1;
        else {
            fprintf(stderr, "bench_optics: unknown argument '%s' (expected --connection, --quick)\n",
                    argv[a]);
            return 2;
        }
    }
    if (connection) {
        bench_connection(quick);
        return 0;
    }
    if (quick) {
        fprintf(stderr, "bench_optics: --quick applies to --connection only\n");
        return 2;
    }
    static inputs in;
    fill_inputs(&in);
    printf("## dropref optics kernels\n\n");
    bench_timing(&in);
    printf("## entry solve accuracy vs iterations\n\n");
    bench_accuracy();
    return 0;
}
