/* test_gl_entry.c — the entry solve of docs/model.md §6 and its pieces
 * (the kernels of src/optics/kernels/entry.h) and the bracketed Newton
 * iteration they run on (kernels/root.h), in a compute shader
 * (tests/gl/optics_harness.comp) against the C oracle, which runs the same
 * kernels in double. As in test_gl_optics.c the inputs are rounded to float
 * first; path counts must agree except within a stated band around the
 * ends of the monotonic pieces, where a float rounding may move a root
 * across an end.
 */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dropref/dr_optics.h"
#include "gl_context.h"
#include "harness.h"
#include "optics_harness.h"
#include "root_solve.h"

/* ---- the entry solve ---------------------------------------------------- */

/* The smallest |g| at the ends of the monotonic pieces, over both sides, in
 * double: where it is small, a float rounding can move a root across an end
 * (a path appears or vanishes: grazing entry, the caustic, m → L). */
static double entry_boundary_distance(double n, dr_vec3 light, dr_vec3 normal)
{
    double lm = light.x * normal.x + light.y * normal.y + light.z * normal.z;
    dr_vec3 x = {light.y * normal.z - light.z * normal.y, light.z * normal.x - light.x * normal.z,
                 light.x * normal.y - light.y * normal.x};
    double cos_xi = sqrt(x.x * x.x + x.y * x.y + x.z * x.z);
    double t_turn = dr_entry_turning_t(n), ends[3] = {0.0, t_turn, 1.0 / n};
    double best = fabs(lm); /* lit directly or not */
    for (int side = 1; side >= -1; side -= 2)
        for (int k = 0; k < 3; k++) {
            if (k == 1 && !(t_turn > 0.0 && t_turn < 1.0 / n))
                continue;
            double g = fabs(dr_entry_residual(n, side * cos_xi, ends[k]));
            if (g < best)
                best = g;
        }
    return best;
}

static void test_entry(GLuint program)
{
    static const int modes[] = {DR_ENTRY_EXACT, 0, 1, 2, 4};
    enum { MODE_COUNT = sizeof modes / sizeof modes[0] };
    /* Within this distance of a piece end (|g| at the end, double) a path
     * count may differ: float rounds g by a few 1e-7, the root's position
     * by sqrt of that near the caustic. */
    const double band_tol = 2e-5;
    printf("entry solve (kernel drk_entry_solve, C dr_entry_solve): n in {1.0001 .. 4}, xi from -0.02 to pi/2, "
           "m = L, K in {exact, 0, 1, 2, 4}\n");
    th_rng rng = th_rng_seeded(23);
    batch b = {0};
    dr_vec3 lights[3] = {unit(0.0, 0.0, -1.0), random_unit(&rng), random_unit(&rng)};
    const int steps = 1200;
    for (int ni = 0; ni < INDEX_COUNT; ni++)
        for (int li = 0; li < 3; li++) {
            dr_vec3 l = lights[li], t1, t2;
            perpendiculars(l, &t1, &t2);
            for (int k = -1; k <= steps; k++) {
                /* sin ξ = (L, m): from slightly lit (ξ < 0) to m = L. */
                double xi = k < 0 ? pi / 2 : -0.02 + (pi / 2 + 0.02) * k / steps;
                double a = 2.0 * pi * th_uniform(&rng);
                double s = sin(xi), c = cos(xi);
                dr_vec3 m = k < 0 ? l
                                  : unit(s * l.x + c * (cos(a) * t1.x + sin(a) * t2.x),
                                         s * l.y + c * (cos(a) * t1.y + sin(a) * t2.y),
                                         s * l.z + c * (cos(a) * t1.z + sin(a) * t2.z));
                for (int mi = 0; mi < MODE_COUNT; mi++) {
                    float *r = batch_add(&b);
                    r[0] = fl(indices[ni]);
                    put_vec(r + 1, l);
                    put_vec(r + 4, m);
                    if (k < 0) { /* m = L exactly, bit for bit */
                        r[4] = r[1];
                        r[5] = r[2];
                        r[6] = r[3];
                    }
                    r[7] = (float)modes[mi];
                }
            }
        }
    if (!run_batch(program, FN_ENTRY_SOLVE, &b)) {
        th_check(0, "entry solve harness run failed");
        return;
    }
    STAT(t_exact, "entry t (exact, cos phi >= 0.05)");
    STAT(t_graze, "entry t (exact, grazing cos phi < 0.05)");
    STAT(a_exact, "entry normal a (exact, cos phi >= 0.05)");
    STAT(d_exact, "entry chord_dir (exact, cos phi >= 0.05)");
    STAT(len_exact, "entry length 2 cos beta (exact, cos phi >= 0.05)");
    STAT(tp_exact, "entry transmission T_p (exact, cos phi >= 0.05)");
    STAT(t_k, "entry t (K Newton steps on the quartic)");
    long count_mismatch = 0, band_mismatch = 0, band_cases = 0, side_mismatch = 0;
    long lit_mismatch = 0, paths_compared = 0, m_eq_l_cases = 0, m_eq_l_ok = 0;
    long k_outliers[2] = {0, 0}, k_paths = 0;
    for (int i = 0; i < b.count; i++) {
        const float *in = rec_in(&b, i), *out = rec_out(&b, i);
        double n = in[0];
        dr_vec3 l = vec_of(in + 1), m = vec_of(in + 4);
        int mode = (int)in[7];
        dr_entry_result r = dr_entry_solve(n, l, m, mode);
        int want = r.lit == DR_LIT_DIRECT ? -1 : r.count;
        int got = (int)out[0];
        int is_m_eq_l = in[1] == in[4] && in[2] == in[5] && in[3] == in[6];
        if (is_m_eq_l) {
            m_eq_l_cases++;
            m_eq_l_ok += got == want;
        }
        double dist = entry_boundary_distance(n, l, m);
        int in_band = dist < band_tol;
        band_cases += in_band;
        if (got != want) {
            if ((got < 0) != (want < 0) && !in_band)
                lit_mismatch++;
            else if (in_band)
                band_mismatch++;
            else {
                count_mismatch++;
                if (count_mismatch <= 5)
                    printf("  count mismatch: n=%.9g L=(%.9g %.9g %.9g) m=(%.9g %.9g %.9g) K=%d: "
                           "GL %d, oracle %d (boundary distance %.3g)\n",
                           n, l.x, l.y, l.z, m.x, m.y, m.z, mode, got, want, dist);
            }
            continue;
        }
        for (int k = 0; k < want; k++) {
            const float *p = out + 1 + 14 * k;
            const dr_entry_path *q = &r.paths[k];
            paths_compared++;
            if ((int)p[11] != q->side)
                side_mismatch++;
            double cos_phi = cos(q->phi);
            if (mode == DR_ENTRY_EXACT) {
                if (cos_phi >= 0.05) {
                    stat_check(&t_exact, p[0], q->t, 0, "n=%.9g xi=%.9g path %d", n,
                               asin(fmax(-1.0, fmin(1.0, l.x * m.x + l.y * m.y + l.z * m.z))), k);
                    check_vec(&a_exact, p + 3, q->entry_normal, "entry", i);
                    check_vec(&d_exact, p + 6, q->chord_dir, "entry", i);
                    stat_check(&len_exact, p[9], q->length, 0, "n=%.9g record %d path %d", n,
                               i, k);
                    stat_check(&tp_exact, p[10], q->transmission, 0, "n=%.9g record %d path %d",
                               n, i, k);
                } else {
                    stat_check(&t_graze, p[0], q->t, 0, "n=%.9g record %d path %d", n, i, k);
                }
            } else {
                /* K steps from the secant point: where a float rounding sends
                 * an iterate to the other side of a fallback decision, the
                 * double oracle does the same for n ± 2 ulp: its spread is
                 * the allowance (an iteration that has not converged is as
                 * sensitive as its trajectory). */
                double allow = 0.0;
                k_paths++;
                for (int dn = -1; dn <= 1; dn += 2) {
                    dr_entry_result r2 = dr_entry_solve(n * (1.0 + dn * two_ulp), l, m, mode);
                    allow = r2.count == r.count ? fmax(allow, fabs(r2.paths[k].t - q->t))
                                                : (double)INFINITY;
                }
                /* Near grazing entry, or with n → 1, K steps are far from
                 * converged and the float and double trajectories part. */
                int loose = cos(q->phi) < 0.1 || n < 1.01;
                if (fabs(dbl(p[0]) - q->t) > 1e-4 + allow) {
                    k_outliers[loose]++;
                    if (!loose && k_outliers[0] <= 8)
                        printf("  K=%d outlier: n=%.9g t GL %.9g oracle %.9g cos phi %.3g\n",
                               mode, n, dbl(p[0]), q->t, cos(q->phi));
                    continue;
                }
                stat_check_allow(&t_k, p[0], q->t, allow, "n=%.9g K=%d record %d path %d", n,
                                 mode, i, k);
            }
        }
    }
    printf("  %d solves, %ld paths compared; %ld within the boundary band (|g(end)| < %.0e), "
           "%ld of those differ in count\n",
           b.count, paths_compared, band_cases, band_tol, band_mismatch);
    th_measure_le("entry path-count mismatches outside the band", (double)count_mismatch, 0.0);
    th_measure_le("entry lit/unlit mismatches outside the band", (double)lit_mismatch, 0.0);
    th_measure_le("entry path side mismatches", (double)side_mismatch, 0.0);
    th_check(m_eq_l_cases > 0 && m_eq_l_ok == m_eq_l_cases,
             "m = L: %ld of %ld solves agree in path count", m_eq_l_ok, m_eq_l_cases);
    printf("  m = L exactly (the axial path, plus the ring for 1.4 < n < 2): %ld of %ld solves "
           "agree in count\n", m_eq_l_ok, m_eq_l_cases);
    stat_report(&t_exact, 1e-4, 0.0);
    stat_report(&a_exact, 1e-4, 0.0);
    stat_report(&d_exact, 1e-4, 0.0);
    stat_report(&t_graze, 1e-3, 0.0);
    stat_report(&len_exact, 1e-4, 0.0);
    stat_report(&tp_exact, 1e-4, 0.0);
    stat_report_allow(&t_k, 1e-4);
    /* Newton on the quartic from the secant point, near grazing entry (cos φ
     * < 0.1) or with n → 1: the quartic is flat there (its extra root, A + B
     * = 0, sits next to the root of g), a few steps are far from converged,
     * and float steps leave the bracket where double steps do not (the
     * fallback bisects). K steps are the paper's iteration; that is its
     * float behaviour, counted here. */
    printf("  K-step paths off by more than 1e-4 + allowance: %ld of %ld near grazing or "
           "with n < 1.01, %ld elsewhere\n", k_outliers[1], k_paths, k_outliers[0]);
    th_measure_le("K-step outliers away from grazing, n >= 1.01", (double)k_outliers[0], 0.0);
    th_measure_le("K-step outliers near grazing or n < 1.01, fraction",
                  (double)k_outliers[1] / (double)(k_paths ? k_paths : 1), 0.01);
    batch_free(&b);
}

static void test_entry_pieces(GLuint program)
{
    printf("entry quartic f, residual g, turning point, deviation (kernels drk_entry_*)\n");
    batch b = {0};
    for (int ni = 0; ni < INDEX_COUNT; ni++)
        for (int ci = -20; ci <= 20; ci++)
            for (int ti = 0; ti <= 100; ti++) {
                float *r = batch_add(&b);
                r[0] = fl(indices[ni]);
                r[1] = fl(ci / 20.0);
                r[2] = fl(ti / 100.0 / indices[ni]);
                r[3] = fl(ti / 100.0 * pi / 2);
            }
    if (!run_batch(program, FN_ENTRY_PIECES, &b)) {
        th_check(0, "entry pieces harness run failed");
        return;
    }
    STAT(f, "entry quartic f");
    STAT(g, "entry residual g");
    STAT(tt, "entry turning t");
    STAT(dev, "entry deviation xi(phi)");
    for (int i = 0; i < b.count; i++) {
        const float *in = rec_in(&b, i), *out = rec_out(&b, i);
        double n = in[0], c = in[1], t = in[2], phi = in[3];
        stat_check(&f, out[0], dr_entry_quartic(n, c, t), 0, "n=%.9g c=%.9g t=%.9g", n, c, t);
        stat_check(&g, out[1], dr_entry_residual(n, c, t), 0, "n=%.9g c=%.9g t=%.9g", n, c, t);
        stat_check(&tt, out[2], dr_entry_turning_t(n), 0, "n=%.9g", n);
        double dev0 = dr_entry_deviation(n, phi), allow = 0.0;
        for (int dn = -1; dn <= 1; dn++)
            for (int dp = -1; dp <= 1; dp++)
                allow = fmax(allow, fabs(dr_entry_deviation(n * (1.0 + dn * two_ulp),
                                                            phi * (1.0 + dp * two_ulp)) - dev0));
        stat_check_allow(&dev, out[3], dev0, allow, "n=%.9g phi=%.9g", n, phi);
    }
    stat_report(&f, 1e-5, 0.0);
    stat_report(&g, 1e-5, 0.0);
    stat_report(&tt, 1e-6, 0.0);
    stat_report_allow(&dev, 1e-6);
    batch_free(&b);
}

/* ---- the root finder ---------------------------------------------------- */

/* The harness's test functions (optics_harness.comp root_g), in double. */
typedef struct root_case {
    int f;
    double k;
} root_case;

static double root_case_g(void *user, double t, double *slope)
{
    const root_case *c = user;
    double u = t - c->k;
    *slope = c->f == 0 ? 3.0 * t * t : 3.0 * u * u + 1e-3;
    return c->f == 0 ? t * t * t - c->k : u * u * u + 1e-3 * u;
}

static void test_root(GLuint program)
{
    printf("bracketed Newton (kernels/root.h): t^3 - k on [0, 2], (t - k)^3 + 1e-3 (t - k) on "
           "[-1, 1]; converged with and without g', and 3 fixed steps\n");
    batch b = {0};
    enum { CASES = 2000 };
    /* mode 0: converge, Newton (32 steps at most, as the entry solve in
     * float); 1: converge, secant and bisection only (200); 2: 3 steps. */
    static const int mode_steps[3] = {32, 200, 3};
    for (int i = 0; i < CASES; i++)
        for (int mode = 0; mode < 3; mode++) {
            float *r = batch_add(&b);
            int f = i % 2;
            double u = (i / 2 + 0.5) / (CASES / 2);
            r[0] = (float)f;
            /* t³ − k: k in [0.01, 7.9]; the flat one: k in ±[0.01, 0.8]. */
            double k = f == 0 ? 0.01 + 7.89 * u
                              : u < 0.5 ? -0.8 + 1.58 * u : 0.01 + 1.58 * (u - 0.5);
            r[1] = fl(k);
            r[2] = f == 0 ? 0.0f : -1.0f;
            r[3] = f == 0 ? 2.0f : 1.0f;
            r[4] = (float)mode_steps[mode];
            r[5] = mode < 2 ? 1.0f : 0.0f;
            r[6] = mode != 1 ? 1.0f : 0.0f;
        }
    if (!run_batch(program, FN_ROOT, &b)) {
        th_check(0, "root harness run failed");
        return;
    }
    const double feps = FLT_EPSILON;
    double worst[2] = {0.0, 0.0};
    int most_steps[2] = {0, 0};
    long fixed_cases = 0, fixed_compared = 0, fixed_steps_mismatch = 0, fixed_outside = 0;
    long capped = 0;
    STAT(fixed, "3 Newton steps, float against double");
    for (int i = 0; i < b.count; i++) {
        const float *in = rec_in(&b, i), *out = rec_out(&b, i);
        root_case c = {(int)in[0], in[1]};
        int mode = i % 3;
        double root = c.f == 0 ? cbrt(c.k) : c.k;
        if (mode < 2) {
            /* g in float: t³ − k to 2 ulp of max(t³, k) over g' = 3t²; the
             * flat one exactly at its root (u = t − k is exact there); and
             * the stop, 2 ulp of t, plus t's own ulp. */
            double eval = c.f == 0 ? 2.0 * feps * c.k / (3.0 * root * root) : 0.0;
            double bound = eval + 4.0 * feps * fabs(root);
            double err = fabs(dbl(out[0]) - root);
            worst[mode] = fmax(worst[mode], err / bound);
            if (out[2] > most_steps[mode])
                most_steps[mode] = (int)out[2];
            capped += (int)out[2] >= mode_steps[mode];
            if (err > bound)
                printf("  f%d k=%.9g mode %d: t %.9g root %.17g error %.3g > bound %.3g\n", c.f,
                       c.k, mode, dbl(out[0]), root, err, bound);
        } else {
            double s, a = in[2], bb = in[3];
            drk_root_result want = drk_root_solve(root_case_g, &c, a, root_case_g(&c, a, &s), bb,
                                                  root_case_g(&c, bb, &s), 3, 0, 0.0);
            /* Three steps from the secant point are not converged: the
             * double iteration for k ± 2 float ulps is the allowance. */
            double allow = 0.0;
            for (int dk = -1; dk <= 1; dk += 2) {
                root_case m = {c.f, c.k + dk * two_ulp * fmax(fabs(c.k), 1e-3)};
                drk_root_result r2 = drk_root_solve(root_case_g, &m, a, root_case_g(&m, a, &s), bb,
                                                    root_case_g(&m, bb, &s), 3, 0, 0.0);
                allow = fmax(allow, fabs(r2.t - want.t));
            }
            /* A float iterate that reaches float precision within the
             * three steps stands on an end of its bracket, and its next
             * Newton step, too small to move it, counts as leaving the
             * bracket: the fallback moves it (the paper's iteration keeps
             * no 2-ulp stop). Where float and double fell back alike, both
             * ran the same steps. */
            fixed_cases++;
            if ((int)out[3] == want.fallbacks) {
                fixed_compared++;
                stat_check_allow(&fixed, out[0], want.t, allow, "f%d k=%.9g", c.f, c.k);
                /* Fewer only where float's g reached 0 exactly. */
                fixed_steps_mismatch += (int)out[2] != want.steps && out[1] != 0.0f;
            }
            fixed_outside += !(out[0] > in[2] && out[0] < in[3]);
        }
    }
    th_measure_le("root, Newton: error / bound", worst[0], 1.0);
    th_measure_le("root, secant and bisection: error / bound", worst[1], 1.0);
    printf("  most steps: Newton %d (limit 32), secant and bisection %d (limit 200)\n",
           most_steps[0], most_steps[1]);
    th_measure_le("root: converged searches that ran into the step limit", (double)capped, 0.0);
    printf("  3 steps: %ld of %ld searches with the same fallbacks in float and double\n",
           fixed_compared, fixed_cases);
    th_measure_le("root, 3 steps: share of searches whose fallbacks differ",
                  1.0 - (double)fixed_compared / (double)(fixed_cases ? fixed_cases : 1), 0.01);
    stat_report_allow(&fixed, 1e-5);
    th_measure_le("root, 3 steps: step counts differing from the double iteration",
                  (double)fixed_steps_mismatch, 0.0);
    th_measure_le("root, 3 steps: iterates off the open bracket", (double)fixed_outside, 0.0);
    batch_free(&b);
}

int main(void)
{
    gl_context *ctx = gtu_context_or_skip("gl_entry", 4, 3, 0);
    GLuint program = optics_harness_program();
    if (program) {
        test_entry(program);
        test_entry_pieces(program);
        test_root(program);
    }
    glDeleteProgram(program);
    gl_context_destroy(ctx);
    return th_finish("gl_entry");
}
