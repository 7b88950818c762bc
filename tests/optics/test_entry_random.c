/* test_entry_random.c — the entry-point solve (dr_entry_solve, model.md
 * §5.3) on 100 000 random cases against the brute-force tracer that shares
 * no code with it (entry_reference.h): random indices (log-uniform in
 * [1, 4] and the common 1.33, 1.5, 2), random light directions, points all
 * over the sphere and where the paths are (ξ in [30°, 90°]), and the
 * shadowed mirror images. Paths missed and spurious must be 0 and the
 * well-conditioned errors below 1e-12 (entry_check.h); then the error after
 * 0, 1, 2, 3, 4, 6 and 8 Newton steps against the exact mode, whose median
 * must not rise with the steps.
 */
#include <stdio.h>

#include "entry_check.h"
#include "harness.h"

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static void random_cases(const scan_grid *g, long count)
{
    th_rng rng = th_rng_seeded(20240611);
    stats st;
    memset(&st, 0, sizeof st);
    sweep sw;
    memset(&sw, 0, sizeof sw);
    sw.cap = 4 * count;
    for (int k = 0; k < SWEEP_LEVELS; k++)
        sw.err[k] = malloc((size_t)sw.cap * sizeof(double));
    static const double fixed_n[3] = {1.33, 1.5, 2.0};
    stats dst;
    memset(&dst, 0, sizeof dst);
    for (long i = 0; i < count; i++) {
        double n;
        if (th_uniform(&rng) < 0.5)
            n = exp(log(4.0) * th_uniform(&rng));
        else
            n = fixed_n[(int)(3 * th_uniform(&rng)) % 3];
        dr_vec3 L = random_dir(&rng), m;
        if (th_uniform(&rng) < 0.5) {
            m = random_dir(&rng);
            double d = L.x * m.x + L.y * m.y + L.z * m.z;
            if (d < 0) {
                if (i % 4 == 0) { /* the shadowed mirror image: direct */
                    run_case(g, n, L, m, -1, &dst, NULL, "random direct");
                }
                m.x = -m.x, m.y = -m.y, m.z = -m.z;
            }
        } else { /* ξ uniform in [30°, 90°]: where the paths are */
            double xi = (30 + 60 * th_uniform(&rng)) * (double)DEG_L;
            m = point_at_xi(L, random_perp(&rng, L), (qd)xi);
        }
        run_case(g, n, L, m, -1, &st, &sw, "random");
    }
    print_stats("random", &st, 1);
    print_stats("random L.m<0", &dst, 0);

    printf("entry solve error vs iterations (%ld reference paths):\n",
           sw.count);
    printf("  %-10s %-12s %-12s %s\n", "iterations", "max |dt|", "median |dt|",
           "count differs from exact");
    double med[SWEEP_LEVELS];
    for (int k = 0; k < SWEEP_LEVELS; k++) {
        qsort(sw.err[k], (size_t)sw.count, sizeof(double), cmp_double);
        double mx = sw.count ? sw.err[k][sw.count - 1] : 0;
        med[k] = sw.count ? sw.err[k][sw.count / 2] : 0;
        char it[16];
        if (sweep_iterations[k] == DR_ENTRY_EXACT)
            snprintf(it, sizeof it, "exact");
        else
            snprintf(it, sizeof it, "%d", sweep_iterations[k]);
        printf("  %-10s %-12.3g %-12.3g %ld\n", it, mx, med[k],
               sweep_iterations[k] == DR_ENTRY_EXACT ? 0L : sw.mismatch[k]);
    }
    th_measure_le("exact mode max t error over the random set",
                  sw.count ? sw.err[SWEEP_LEVELS - 1][sw.count - 1] : 1,
                  1e-12);
    double worst_rise = 0;
    for (int k = 0; k + 1 < SWEEP_LEVELS; k++)
        worst_rise = dmax(worst_rise, med[k + 1] - med[k]);
    th_measure_le("median t error rise from one iteration count to the next",
                  worst_rise, 2 * DBL_EPSILON * 0.25);
    for (int k = 0; k < SWEEP_LEVELS; k++)
        free(sw.err[k]);
}


int main(void)
{
    static scan_grid grid;
    grid_build(&grid);
    random_cases(&grid, 100000);
    return th_finish("test_optics_entry_random");
}
