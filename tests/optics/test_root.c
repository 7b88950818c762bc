/* test_root.c — the bracketed safeguarded Newton iteration (kernels/root.h,
 * driven through drk_root_solve of src/optics/root_solve.h) against roots
 * known in closed form and evaluated in __float128: every root of the
 * Chebyshev polynomials T_2 … T_9 (cos((2k − 1)π / 2n), one per monotonic
 * piece between the extrema cos(jπ/n)), a root at 0, and a root of
 * atan(10t − 3), where Newton steps from afar leave the bracket.
 *
 * Measured, each beside its derived bound: the error of the converged root
 * (the evaluation error of g over |g'| at the root, plus the stopping
 * tolerance), the steps spent, that no point outside the bracket is ever
 * evaluated, that a fixed step count is spent exactly, and that the
 * function-pointer form and a loop driving the kernel by hand agree bit for
 * bit. The edge cases: a root at an end, no sign change, an empty bracket.
 */
#include <float.h>
#include <math.h>
#include "quad_ref.h"
#include <stdio.h>
#include <string.h>

#include "harness.h"
#include "kernels/root.h"
#include "root_solve.h"

__extension__ typedef __float128 qd;

typedef struct probe {
    int kind;          /* 0: T_n, 1: t (1 + t²), 2: atan(10 t − 3) */
    int n;             /* the Chebyshev degree */
    int derivative;    /* 0: report g' = 0 (secant and bisection only) */
    double lo, hi;     /* the bracket, to check every point against */
    long evaluations, outside;
} probe;

static double chebyshev(int n, double t, double *slope)
{
    /* T_{k+1} = 2t T_k − T_{k−1}, and its derivative term by term. */
    double t0 = 1.0, t1 = t, d0 = 0.0, d1 = 1.0;
    for (int k = 1; k < n; k++) {
        double t2 = 2.0 * t * t1 - t0, d2 = 2.0 * t1 + 2.0 * t * d1 - d0;
        t0 = t1;
        t1 = t2;
        d0 = d1;
        d1 = d2;
    }
    *slope = d1;
    return t1;
}

static double probe_g(void *user, double t, double *slope)
{
    probe *p = user;
    p->evaluations++;
    if (!(t > p->lo && t < p->hi))
        p->outside++;
    double g, d;
    if (p->kind == 0) {
        g = chebyshev(p->n, t, &d);
    } else if (p->kind == 1) {
        g = t * (1.0 + t * t);
        d = 1.0 + 3.0 * t * t;
    } else {
        double u = 10.0 * t - 3.0;
        g = atan(u);
        d = 10.0 / (1.0 + u * u);
    }
    *slope = p->derivative ? d : 0.0;
    return g;
}

/* The same iteration driven by hand through the kernel: what the entry solve
 * and the shaders do. */
static drk_root kernel_loop(probe *p, double a, double ga, double b, double gb, int steps,
                            int converge, double scale)
{
    drk_root s = drk_root_begin(a, ga, b, gb, steps, converge != 0, scale);
    double slope = 0.0;
    while (s.state != DRK_ROOT_DONE) {
        if (s.state == DRK_ROOT_WANTS_G)
            s = drk_root_take_g(s, probe_g(p, s.t, &slope));
        else
            s = drk_root_take_step(s, slope != 0.0 ? s.gt / slope : DRK_INFINITY);
    }
    return s;
}

static int same_bits(double x, double y) { return memcmp(&x, &y, sizeof x) == 0; }

int main(void)
{
    const double eps = DBL_EPSILON;
    const qd pi_q = acosq(-1);
    double worst_ratio[3] = {0.0, 0.0, 0.0}; /* error / bound, per mode */
    int most_steps[3] = {0, 0, 0};
    long roots = 0, outside = 0, kernel_mismatch = 0, count_mismatch = 0;
    for (int n = 2; n <= 9; n++)
        for (int j = 0; j < n; j++) {
            /* The piece between the extrema cos((j + 1)π/n) and cos(jπ/n):
             * its root is cos((2j + 1)π / 2n). */
            double a = (double)cosq((j + 1) * pi_q / n), b = (double)cosq(j * pi_q / n);
            qd root = cosq((2 * j + 1) * pi_q / (2 * n));
            double rd = (double)root, slope_at_root;
            (void)chebyshev(n, rd, &slope_at_root);
            for (int mode = 0; mode < 3; mode++) {
                /* 0: Newton, relative tolerance; 1: secant and bisection
                 * only; 2: Newton, absolute tolerance below 1. */
                probe p = {0, n, mode != 1, a, b, 0, 0};
                double scale = mode == 2 ? 1.0 : 0.0, s;
                double ga = chebyshev(n, a, &s), gb = chebyshev(n, b, &s);
                p.evaluations = 0;
                drk_root_result r = drk_root_solve(probe_g, &p, a, ga, b, gb, 200, 1, scale);
                roots++;
                outside += p.outside;
                /* The three-term recurrence evaluates T_n on [−1, 1] to
                 * n² eps; over |T_n'| that moves the root, and the stop
                 * leaves up to 2 ulp of max(|t|, scale) plus the ulp of t. */
                double bound = 2.0 * n * n * eps / fabs(slope_at_root) +
                               4.0 * eps * fmax(fabs(rd), scale);
                double err = (double)fabsq((qd)r.t - root);
                if (!r.found)
                    err = INFINITY;
                worst_ratio[mode] = fmax(worst_ratio[mode], err / bound);
                if (err > bound)
                    printf("  T_%d root %d mode %d: t %.17g, error %.3g > bound %.3g\n", n, j,
                           mode, r.t, err, bound);
                if (r.steps > most_steps[mode])
                    most_steps[mode] = r.steps;
                drk_root k = kernel_loop(&p, a, ga, b, gb, 200, 1, scale);
                if (!same_bits(k.t, r.t) || !same_bits(k.gt, r.g) || k.steps != r.steps)
                    kernel_mismatch++;
            }
            /* A fixed number of steps is spent exactly unless g reaches 0
             * (the secant point of a symmetric piece is its root 0), and
             * stays inside the bracket. */
            for (int steps = 0; steps <= 4; steps++) {
                probe p = {0, n, 1, a, b, 0, 0};
                double s, ga = chebyshev(n, a, &s), gb = chebyshev(n, b, &s);
                drk_root_result r = drk_root_solve(probe_g, &p, a, ga, b, gb, steps, 0, 0.0);
                outside += p.outside;
                count_mismatch += (r.steps != steps && r.g != 0.0) || !(r.t > a && r.t < b);
                drk_root k = kernel_loop(&p, a, ga, b, gb, steps, 0, 0.0);
                if (!same_bits(k.t, r.t) || !same_bits(k.gt, r.g) || k.steps != r.steps)
                    kernel_mismatch++;
            }
        }
    printf("Chebyshev T_2..T_9: %ld roots x 3 modes\n", roots / 3);
    static const char *const mode_names[3] = {"Newton, relative stop",
                                              "secant/bisection only", "Newton, scale 1"};
    for (int mode = 0; mode < 3; mode++) {
        char label[120];
        snprintf(label, sizeof label, "T_n roots (%s): error / bound", mode_names[mode]);
        th_measure_le(label, worst_ratio[mode], 1.0);
        printf("  most steps (%s): %d\n", mode_names[mode], most_steps[mode]);
    }
    /* Newton converges quadratically from the secant point: a handful of
     * steps; alternate secant and bisection steps at least halve the
     * bracket every two steps, 2 log2(1/eps) = 104 at most. */
    th_measure_le("T_n most Newton steps", most_steps[0], 12.0);
    th_measure_le("T_n most secant/bisection steps", most_steps[1], 2.0 * 52.0);

    /* A root at 0, where a relative tolerance means nothing: with scale 1
     * the search ends within a few ulp of 1 of it. */
    {
        probe p = {1, 0, 1, -0.5, 2.0, 0, 0};
        double s, ga = probe_g(&p, -0.5, &s), gb = probe_g(&p, 2.0, &s);
        p.evaluations = p.outside = 0; /* the ends are the caller's */
        drk_root_result r = drk_root_solve(probe_g, &p, -0.5, ga, 2.0, gb, 200, 1, 1.0);
        outside += p.outside;
        printf("root at 0 of t(1 + t^2) on [-0.5, 2], scale 1: t %.3g after %d steps\n", r.t,
               r.steps);
        th_measure_le("root at 0: |t|", fabs(r.t), 4.0 * eps);
        th_measure_le("root at 0: steps", r.steps, 12.0);
    }
    /* atan(10t − 3) on [−5, 5]: Newton from afar overshoots the bracket and
     * falls back; the root 0.3 is still found to its bound. */
    {
        probe p = {2, 0, 1, -5.0, 5.0, 0, 0};
        double s, ga = probe_g(&p, -5.0, &s), gb = probe_g(&p, 5.0, &s);
        p.evaluations = p.outside = 0; /* the ends are the caller's */
        drk_root_result r = drk_root_solve(probe_g, &p, -5.0, ga, 5.0, gb, 200, 1, 0.0);
        outside += p.outside;
        /* u = 10t − 3 carries the rounding of 10t and of the difference
         * (≤ 2 ulp of 3), over du/dt = 10; plus the stop. */
        double bound = 2.0 * 3.0 * eps / 10.0 + 4.0 * eps * 0.3;
        double err = (double)fabsq((qd)r.t - (qd)3 / 10);
        printf("atan(10t - 3) on [-5, 5]: t %.17g after %d steps, %d fallbacks\n", r.t, r.steps,
               r.fallbacks);
        th_measure_le("atan root: error / bound", err / bound, 1.0);
        th_check(r.fallbacks > 0, "atan root: Newton left the bracket (%d fallbacks)",
                 r.fallbacks);
    }
    th_measure_le("points evaluated outside the open bracket", (double)outside, 0.0);
    th_measure_le("fixed step counts not spent exactly, or a point off the bracket",
                  (double)count_mismatch, 0.0);
    th_measure_le("function-pointer form differing from the kernel loop", (double)kernel_mismatch,
                  0.0);

    /* Edge cases. */
    {
        probe p = {0, 3, 1, -1.0, 1.0, 0, 0};
        drk_root_result r = drk_root_solve(probe_g, &p, 0.0, 0.0, 1.0, 1.0, 200, 1, 0.0);
        th_check(r.found && r.t == 0.0 && r.steps == 0 && p.evaluations == 0,
                 "g(a) = 0: a is the root, no evaluation (t %g, %ld evaluations)", r.t,
                 p.evaluations);
        r = drk_root_solve(probe_g, &p, -1.0, -1.0, 0.5, 0.0, 200, 1, 0.0);
        th_check(r.found && r.t == 0.5 && r.steps == 0, "g(b) = 0: b is the root (t %g)", r.t);
        r = drk_root_solve(probe_g, &p, -1.0, 1.0, 1.0, 2.0, 200, 1, 0.0);
        th_check(!r.found && p.evaluations == 0, "no sign change: no root, no evaluation");
        r = drk_root_solve(probe_g, &p, 1.0, -1.0, 0.5, 1.0, 200, 1, 0.0);
        th_check(!r.found && p.evaluations == 0, "a > b: no root, no evaluation");
    }
    return th_finish("optics_root");
}
