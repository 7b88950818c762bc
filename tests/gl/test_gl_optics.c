/* test_gl_optics.c — every function of src/gl/shaders/optics.glsl, run in a
 * compute shader (tests/gl/optics_harness.comp) on dense sweeps of inputs,
 * against the C oracle (dr_optics.h).
 *
 * The inputs are rounded to float first; the oracle is evaluated in double
 * on exactly those float values, so the measured differences are the
 * float port's own. For every quantity the test prints the largest absolute
 * and relative difference and the input where it occurs, and holds it to a
 * threshold stated below. Discrete outcomes (path counts, TIR, LOD levels)
 * must agree except within a stated band around their decision boundaries,
 * where a float rounding may legitimately flip them; those cases are
 * counted and reported.
 */
#include <float.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dropref/dr_optics.h"
#include "gl_context.h"
#include "gl_shader.h"
#include "gl_shader_sources.h"
#include "gl_harness.h"
#include "gl_test_util.h"
#include "harness.h"

#ifndef DROPREF_GL_TEST_DIR
#define DROPREF_GL_TEST_DIR "."
#endif

enum {
    FN_FRESNEL = 0, FN_REFRACT, FN_VIEW_CHORD, FN_ENTRY_SOLVE, FN_ENTRY_PIECES,
    FN_TABLE1, FN_LOBES, FN_HEMISPHERE, FN_LOD, FN_LEVELS
};

static const double pi = DR_PI;
static const double indices[] = {1.0001, 1.33, 1.5, 1.9, 2.0, 4.0};
enum { INDEX_COUNT = sizeof indices / sizeof indices[0] };

/* Two float ulps, relative. */
static const double two_ulp = 2.0 * 0x1.0p-24;

/* ---- Fresnel ------------------------------------------------------------ */

static void test_fresnel(GLuint program)
{
    printf("Fresnel (dr_fresnel_unpolarized): n in {1.0001 .. 4}, both sides, cos_i in [0,1]\n");
    batch b = {0};
    for (int ni = 0; ni < INDEX_COUNT; ni++)
        for (int side = 0; side <= 1; side++) {
            for (int k = 0; k <= 4000; k++) {
                float *r = batch_add(&b);
                r[0] = fl(indices[ni]);
                r[1] = fl(k / 4000.0);
                r[2] = (float)side;
            }
            /* Around the critical angle from inside, sin θc = 1/n. */
            double n = indices[ni], cos_c = sqrt(1.0 - 1.0 / (n * n));
            for (int k = -200; k <= 200; k++) {
                float *r = batch_add(&b);
                r[0] = fl(n);
                r[1] = fl(fmin(1.0, fmax(0.0, cos_c + k * 1e-6)));
                r[2] = (float)side;
            }
        }
    if (!run_batch(program, FN_FRESNEL, &b)) {
        th_check(0, "Fresnel harness run failed");
        return;
    }
    STAT(rs, "Fresnel rs");
    STAT(rp, "Fresnel rp");
    STAT(rr, "Fresnel R");
    STAT(tt, "Fresnel T");
    STAT(ct, "Fresnel cos_t");
    STAT(band_t, "Fresnel T near the critical angle");
    long tir_mismatch = 0, band = 0, band_flips = 0;
    for (int i = 0; i < b.count; i++) {
        const float *in = rec_in(&b, i), *out = rec_out(&b, i);
        double n = in[0], c = in[1];
        int side = in[2] != 0.0f;
        dr_fresnel f = dr_fresnel_unpolarized(n, c, side ? DR_FROM_INSIDE : DR_FROM_OUTSIDE);
        /* cos² θt in double: within 1e-5 of 0 (the critical angle) cos θt
         * = sqrt(cos² θt) turns a float rounding of 1e-7 into ~3e-4. */
        double r = side ? n : 1.0 / n;
        double cos2_t = (1.0 - r) * (1.0 + r) + r * r * c * c;
        int near_critical = side && fabs(cos2_t) < 1e-5;
        if ((out[5] != 0.0f) != (f.tir != 0)) {
            if (near_critical)
                band_flips++;
            else
                tir_mismatch++;
            continue;
        }
        if (near_critical) {
            band++;
            stat_check(&band_t, out[3], f.t, 0, "n=%.9g cos_i=%.9g inside", n, c);
        }
        /* The oracle's own spread over n, cos_i ± 2 ulp. */
        double allow[5] = {0, 0, 0, 0, 0};
        for (int dn = -1; dn <= 1; dn++)
            for (int dc = -1; dc <= 1; dc++) {
                dr_fresnel g = dr_fresnel_unpolarized(n * (1.0 + dn * two_ulp),
                                                      fmin(1.0, c * (1.0 + dc * two_ulp)),
                                                      side ? DR_FROM_INSIDE : DR_FROM_OUTSIDE);
                double d[5] = {g.rs - f.rs, g.rp - f.rp, g.r - f.r, g.t - f.t, g.cos_t - f.cos_t};
                for (int k = 0; k < 5; k++)
                    allow[k] = fmax(allow[k], fabs(d[k]));
            }
        const char *sn = side ? "inside" : "outside";
        stat_check_allow(&rs, out[0], f.rs, allow[0], "n=%.9g cos_i=%.9g %s", n, c, sn);
        stat_check_allow(&rp, out[1], f.rp, allow[1], "n=%.9g cos_i=%.9g %s", n, c, sn);
        stat_check_allow(&rr, out[2], f.r, allow[2], "n=%.9g cos_i=%.9g %s", n, c, sn);
        stat_check_allow(&tt, out[3], f.t, allow[3], "n=%.9g cos_i=%.9g %s", n, c, sn);
        stat_check_allow(&ct, out[4], f.cos_t, allow[4], "n=%.9g cos_i=%.9g %s", n, c, sn);
    }
    stat_report_allow(&rs, 2e-6);
    stat_report_allow(&rp, 2e-6);
    stat_report_allow(&rr, 2e-6);
    stat_report_allow(&tt, 2e-6);
    stat_report_allow(&ct, 2e-6);
    printf("  critical-angle band |cos^2 theta_t| < 1e-5: %ld values, %ld TIR flips\n", band,
           band_flips);
    stat_report(&band_t, 2e-3, 0.0);
    th_measure_le("Fresnel TIR flag mismatches outside the band", (double)tir_mismatch, 0.0);
    batch_free(&b);
}

/* ---- Snell and the view chord ------------------------------------------ */

static void test_refraction(GLuint program)
{
    printf("Snell (dr_refract) and the view chord (dr_view_refract)\n");
    th_rng rng = th_rng_seeded(11);
    batch sn = {0}, vc = {0};
    for (int ni = 0; ni < INDEX_COUNT; ni++) {
        double n = indices[ni];
        for (int k = 0; k <= 2000; k++) {
            dr_vec3 normal = random_unit(&rng), t1, t2;
            perpendiculars(normal, &t1, &t2);
            /* cos_i from grazing (0) to normal incidence (1), ends included. */
            double c = k / 2000.0, s = sqrt(1.0 - c * c), a = 2.0 * pi * th_uniform(&rng);
            dr_vec3 dir = unit(-c * normal.x + s * (cos(a) * t1.x + sin(a) * t2.x),
                               -c * normal.y + s * (cos(a) * t1.y + sin(a) * t2.y),
                               -c * normal.z + s * (cos(a) * t1.z + sin(a) * t2.z));
            for (int inside = 0; inside <= 1; inside++) {
                float *r = batch_add(&sn);
                put_vec(r, dir);
                put_vec(r + 3, normal);
                r[6] = fl(inside ? n : 1.0 / n);
            }
            float *r = batch_add(&vc);
            r[0] = fl(n);
            put_vec(r + 1, dir);
            put_vec(r + 4, normal);
        }
    }
    if (!run_batch(program, FN_REFRACT, &sn) || !run_batch(program, FN_VIEW_CHORD, &vc)) {
        th_check(0, "refraction harness run failed");
        return;
    }
    STAT(st, "Snell direction");
    long flag_mismatch = 0, band = 0;
    for (int i = 0; i < sn.count; i++) {
        const float *in = rec_in(&sn, i), *out = rec_out(&sn, i);
        dr_vec3 dir = vec_of(in), normal = vec_of(in + 3), t = {0, 0, 0};
        double eta = in[6];
        int ok = dr_refract(dir, normal, eta, &t);
        double cos_i = -(dir.x * normal.x + dir.y * normal.y + dir.z * normal.z);
        double sin2_t = eta * eta * (1.0 - cos_i) * (1.0 + cos_i);
        if ((out[0] != 0.0f) != (ok != 0)) {
            if (fabs(sin2_t - 1.0) < 1e-5)
                band++;
            else
                flag_mismatch++;
            continue;
        }
        if (ok && fabs(sin2_t - 1.0) >= 1e-5)
            check_vec(&st, out + 1, t, "Snell", i);
    }
    stat_report(&st, 1e-5, 0.0);
    printf("  TIR flips within |sin^2 theta_t - 1| < 1e-5: %ld\n", band);
    th_measure_le("Snell TIR flag mismatches outside the band", (double)flag_mismatch, 0.0);

    STAT(ci, "view chord cos_i");
    STAT(ctt, "view chord cos_t");
    STAT(ch, "view chord length");
    STAT(vin, "view chord inside_dir");
    STAT(ven, "view chord exit_normal");
    STAT(ved, "view chord exit_dir");
    for (int i = 0; i < vc.count; i++) {
        const float *in = rec_in(&vc, i), *out = rec_out(&vc, i);
        double n = in[0];
        dr_vec3 dir = vec_of(in + 1), normal = vec_of(in + 4);
        dr_view_chord c = dr_view_refract(n, dir, normal);
        /* Sensitivity: n ± 2 ulp, the direction tilted toward or away from
         * the normal by 2 ulp (cos_i moves by about that much), and the
         * lengths of both ± 2 ulp. */
        double allow[12] = {0};
        for (int dn = -1; dn <= 1; dn++)
            for (int dd = -1; dd <= 1; dd++)
                for (int ds = -1; ds <= 1; ds++)
                    for (int dm = -1; dm <= 1; dm++) {
                double e = dd * two_ulp, sc = 1.0 + ds * two_ulp, sm = 1.0 + dm * two_ulp;
                dr_vec3 n2 = {normal.x * sm, normal.y * sm, normal.z * sm};
                /* Not renormalised: |dir| ≠ 1 by up to an ulp is part of the
                 * input's float rounding (the oracle re-measures the angle at
                 * P_b from |T|, which inherits it). */
                dr_vec3 d2 = {(dir.x + e * normal.x) * sc, (dir.y + e * normal.y) * sc,
                              (dir.z + e * normal.z) * sc};
                dr_view_chord q = dr_view_refract(n * (1.0 + dn * two_ulp), d2, n2);
                double dv[12] = {q.cos_i - c.cos_i, q.cos_t - c.cos_t, q.chord - c.chord,
                                 q.inside_dir.x - c.inside_dir.x, q.inside_dir.y - c.inside_dir.y,
                                 q.inside_dir.z - c.inside_dir.z, q.exit_normal.x - c.exit_normal.x,
                                 q.exit_normal.y - c.exit_normal.y, q.exit_normal.z - c.exit_normal.z,
                                 q.exit_dir.x - c.exit_dir.x, q.exit_dir.y - c.exit_dir.y,
                                 q.exit_dir.z - c.exit_dir.z};
                for (int k = 0; k < 12; k++)
                    allow[k] = fmax(allow[k], fabs(dv[k]));
            }
        double want[12] = {c.cos_i, c.cos_t, c.chord, c.inside_dir.x, c.inside_dir.y,
                           c.inside_dir.z, c.exit_normal.x, c.exit_normal.y, c.exit_normal.z,
                           c.exit_dir.x, c.exit_dir.y, c.exit_dir.z};
        stat *which[12] = {&ci, &ctt, &ch, &vin, &vin, &vin, &ven, &ven, &ven, &ved, &ved, &ved};
        for (int k = 0; k < 12; k++)
            stat_check_allow(which[k], out[k], want[k], allow[k], "n=%.9g cos_i=%.9g value %d",
                             n, c.cos_i, k);
    }
    stat_report_allow(&ci, 1e-5);
    stat_report_allow(&ctt, 1e-5);
    stat_report_allow(&ch, 1e-5);
    stat_report_allow(&vin, 1e-5);
    stat_report_allow(&ven, 1e-5);
    stat_report_allow(&ved, 1e-5);
    batch_free(&sn);
    batch_free(&vc);
}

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
    printf("entry solve (dr_entry_solve): n in {1.0001 .. 4}, xi from -0.02 to pi/2, "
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
    printf("entry quartic f, residual g, turning point, deviation\n");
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

/* ---- shading ------------------------------------------------------------ */

static void test_shading(GLuint program)
{
    printf("Table 1, diffuse and specular lobes, Bouguer-Beer\n");
    th_rng rng = th_rng_seeded(37);
    batch tb = {0}, lb = {0};
    for (int s = 0; s <= 1; s++)
        for (int a = 0; a <= 1; a++)
            for (int k = 0; k < 400; k++) {
                float *r = batch_add(&tb);
                r[0] = (float)s;
                r[1] = (float)a;
                r[2] = fl(th_uniform(&rng));
                r[3] = fl(k / 399.0);
            }
    static const double roughness[] = {0.02, 0.1, 0.3, 0.7, 1.0};
    for (int k = 0; k < 20000; k++) {
        float *r = batch_add(&lb);
        put_vec(r, random_unit(&rng));
        put_vec(r + 3, random_unit(&rng));
        put_vec(r + 6, random_unit(&rng));
        r[9] = fl(roughness[k % 5]);
        r[10] = fl(3.0 * th_uniform(&rng));
        r[11] = fl(0.01 * th_uniform(&rng));
        r[12] = fl(0.0);
        r[13] = fl(4.0 * th_uniform(&rng));
    }
    if (!run_batch(program, FN_TABLE1, &tb) || !run_batch(program, FN_LOBES, &lb)) {
        th_check(0, "shading harness run failed");
        return;
    }
    STAT(td, "Table 1 diffuse factor");
    STAT(ts, "Table 1 specular factor");
    for (int i = 0; i < tb.count; i++) {
        const float *in = rec_in(&tb, i), *out = rec_out(&tb, i);
        dr_factors f = dr_table1(in[0] != 0.0f ? DR_SURFACE_BACK : DR_SURFACE_FRONT,
                                 in[1] != 0.0f ? DR_ARRIVAL_REFRACTED : DR_ARRIVAL_DIRECT,
                                 in[2], in[3]);
        stat_check(&td, out[0], f.diffuse, 0, "record %d", i);
        stat_check(&ts, out[1], f.specular, 0, "record %d", i);
    }
    stat_report(&td, 2e-7, 0.0);
    stat_report(&ts, 2e-7, 0.0);
    STAT(ld, "diffuse lobe");
    stat ls[5] = {{"specular lobe m=0.02 (rel. to max(1, value))", 0, 0, "", "", 0, 0, ""},
                  {"specular lobe m=0.1 (rel. to max(1, value))", 0, 0, "", "", 0, 0, ""},
                  {"specular lobe m=0.3 (rel. to max(1, value))", 0, 0, "", "", 0, 0, ""},
                  {"specular lobe m=0.7 (rel. to max(1, value))", 0, 0, "", "", 0, 0, ""},
                  {"specular lobe m=1 (rel. to max(1, value))", 0, 0, "", "", 0, 0, ""}};
    STAT(be, "Bouguer-Beer");
    for (int i = 0; i < lb.count; i++) {
        const float *in = rec_in(&lb, i), *out = rec_out(&lb, i);
        double want = dr_specular_lobe(vec_of(in), vec_of(in + 3), vec_of(in + 6), in[9]);
        stat_check(&ld, out[0], dr_diffuse_lobe(vec_of(in), vec_of(in + 3)), 0, "record %d", i);
        /* The lobe reaches ~1e3 for m = 0.02: its error scales with it. */
        double scale = fmax(1.0, fabs(want));
        stat_check(&ls[i % 5], dbl(out[1]) / scale, want / scale, 0, "record %d", i);
        for (int c = 0; c < 3; c++)
            stat_check(&be, out[2 + c], dr_beer(in[10 + c], in[13]), 0, "chi=%.9g len=%.9g",
                       dbl(in[10 + c]), dbl(in[13]));
    }
    stat_report(&ld, 2e-7, 0.0);
    /* Beckmann's exp(−tan² θh / m²): the float rounding of (N, h) and of
     * the unit vectors themselves moves tan² θh = (1 − (N,h)²)/(N,h)² by a
     * few 1e-7, D's relative value by that over m²: 2e-5 + 6e-7 / m². */
    for (int k = 0; k < 5; k++)
        stat_report(&ls[k], 2e-5 + 6e-7 / (roughness[k] * roughness[k]), 0.0);
    stat_report(&be, 2e-6, 0.0);
    batch_free(&tb);
    batch_free(&lb);
}

/* ---- hemisphere --------------------------------------------------------- */

static void test_hemisphere(GLuint program)
{
    printf("hemisphere parametrisation, inverse and frame; visible cap parametrisation\n");
    th_rng rng = th_rng_seeded(41);
    batch b = {0};
    for (int i = 0; i <= 100; i++)
        for (int j = 0; j <= 100; j++) {
            float *r = batch_add(&b);
            r[0] = fl(i / 100.0);
            r[1] = fl(j / 100.0);
            r[2] = fl(0.5 + 2.0 * th_uniform(&rng));
            dr_vec3 pole = random_unit(&rng);
            if (i == 0 && j < 4) { /* the frame's special poles: ±z, −0 */
                static const double pz[4] = {1.0, -1.0, 1e-30, -1e-30};
                pole = unit(j < 2 ? 0.0 : 1.0, 0.0, pz[j]);
            }
            put_vec(r + 3, pole);
            /* q = R/d of the visible cap: 0 (the hemisphere) and 1e-6 … 0.98 */
            r[6] = (i + j) % 7 == 0 ? 0.0f : fl(0.98 * pow(th_uniform(&rng), 3.0) + 1e-6);
        }
    if (!run_batch(program, FN_HEMISPHERE, &b)) {
        th_check(0, "hemisphere harness run failed");
        return;
    }
    STAT(off, "hemisphere offset / radius");
    STAT(fr, "hemisphere frame tx, ty");
    STAT(uv, "hemisphere uv (inverse)");
    STAT(cap, "visible cap offset / radius");
    for (int i = 0; i < b.count; i++) {
        const float *in = rec_in(&b, i), *out = rec_out(&b, i);
        double radius = in[2];
        dr_vec3 o = dr_hemisphere_offset(in[0], in[1], radius), tx, ty;
        float scaled[3] = {fl(dbl(out[0]) / radius), fl(dbl(out[1]) / radius),
                           fl(dbl(out[2]) / radius)};
        dr_vec3 o_unit = {o.x / radius, o.y / radius, o.z / radius};
        check_vec(&off, scaled, o_unit, "hemisphere", i);
        dr_vec3 c = dr_cap_offset(in[0], in[1], radius, in[6]);
        float cap_scaled[3] = {fl(dbl(out[11]) / radius), fl(dbl(out[12]) / radius),
                               fl(dbl(out[13]) / radius)};
        dr_vec3 c_unit = {c.x / radius, c.y / radius, c.z / radius};
        check_vec(&cap, cap_scaled, c_unit, "visible cap", i);
        dr_hemisphere_frame(vec_of(in + 3), &tx, &ty);
        check_vec(&fr, out + 3, tx, "frame tx", i);
        check_vec(&fr, out + 6, ty, "frame ty", i);
        double u, v;
        dr_hemisphere_uv(o, radius, &u, &v);
        stat_check(&uv, out[9], u, 0, "u=%.9g v=%.9g", dbl(in[0]), dbl(in[1]));
        stat_check(&uv, out[10], v, 0, "u=%.9g v=%.9g", dbl(in[0]), dbl(in[1]));
    }
    stat_report(&off, 1e-6, 0.0);
    /* the hemisphere's bound: (q + w)/(1 + q w) and sqrt((1 − q)(1 + q)) add
     * a few float ulps to its */
    stat_report(&cap, 1e-6, 0.0);
    stat_report(&fr, 1e-6, 0.0);
    stat_report(&uv, 1e-5, 0.0);
    batch_free(&b);
}

/* ---- level of detail ---------------------------------------------------- */

/* The level boundaries sit where ring_max_sector(L) = α; within this
 * relative distance a float α may land on the other side. */
static int near_level_boundary(double alpha, int level)
{
    const double tol = 2e-6;
    double hi = dr_lod_ring_max_sector(level);
    double lo = level > 1 ? dr_lod_ring_max_sector(level - 1) : (double)INFINITY;
    return fabs(hi - alpha) <= tol * alpha || fabs(lo - alpha) <= tol * alpha;
}

static void test_lod(GLuint program)
{
    printf("LOD (dr_lod_compute): R, d, viewport, projection, dp sweeps; perspective and ortho\n");
    batch b = {0};
    static const int viewports[][2] = {{1280, 720}, {64, 48}, {1, 1}};
    static const double dps[] = {0.25, 0.5, 1.0, 2.0};
    static const int caps[] = {0, 16, 64};
    for (int vi = 0; vi < 3; vi++)
        for (int di = 0; di < 4; di++)
            for (int ortho = 0; ortho <= 1; ortho++)
                for (int ri = 0; ri <= 120; ri++)
                    for (int dd = 0; dd <= (ortho ? 0 : 8); dd++) {
                        float *r = batch_add(&b);
                        r[0] = fl(pow(10.0, -4.0 + 5.0 * ri / 120.0));
                        r[1] = fl(pow(10.0, -1.0 + 4.0 * dd / 8.0));
                        r[2] = (float)viewports[vi][0];
                        r[3] = (float)viewports[vi][1];
                        r[4] = fl(1.0 / tan(0.5 * 0.9) * 720.0 / 1280.0);
                        r[5] = fl(1.0 / tan(0.5 * 0.9));
                        r[6] = fl(dps[di]);
                        r[7] = (float)ortho;
                        r[8] = (float)caps[(ri + dd) % 3];
                    }
    batch lv = {0};
    for (int k = 0; k <= 4096; k++) {
        float *r = batch_add(&lv);
        r[0] = (float)k;                                /* level 0 .. 4096 */
        r[1] = fl(pow(10.0, -4.0 + 4.8 * k / 4096.0)); /* alpha 1e-4 .. 6.3 */
        r[2] = fl(-1.0 + 2.0 * k / 4096.0);            /* asin/acos argument */
        r[3] = fl(tan(-1.55 + 3.1 * k / 4096.0));      /* atan argument */
    }
    if (!run_batch(program, FN_LOD, &b) || !run_batch(program, FN_LEVELS, &lv)) {
        th_check(0, "LOD harness run failed");
        return;
    }
    STAT(al, "LOD alpha");
    long below_mismatch = 0, sectors_mismatch = 0, sectors_band = 0, level_mismatch = 0;
    long level_band = 0, derived_mismatch = 0;
    for (int i = 0; i < b.count; i++) {
        const float *in = rec_in(&b, i), *out = rec_out(&b, i);
        dr_lod_desc d = {0};
        d.radius = in[0];
        d.distance = in[1];
        d.width = (int)in[2];
        d.height = (int)in[3];
        d.sx = in[4];
        d.sy = in[5];
        d.dp = in[6];
        d.ortho = in[7] != 0.0f;
        d.cap = (int)in[8];
        dr_lod lod;
        if (dr_lod_compute(&d, &lod, NULL) != DR_OK) {
            th_check(0, "dr_lod_compute rejected record %d", i);
            continue;
        }
        stat_check(&al, out[0], lod.alpha, 0, "R=%.9g d=%.9g %dx%d dp=%.3g %s", d.radius,
                   d.distance, d.width, d.height, d.dp, d.ortho ? "ortho" : "persp");
        if ((out[1] != 0.0f) != (lod.below_tolerance != 0))
            below_mismatch++;
        double x = 2.0 * pi / lod.alpha;
        if ((int)out[2] != lod.sectors) {
            if (fabs(x - round(x)) <= 2e-6 * x)
                sectors_band++;
            else
                sectors_mismatch++;
        }
        int at_boundary = near_level_boundary(lod.alpha, lod.edge_level) ||
                          near_level_boundary(lod.alpha, (int)out[3]);
        if ((int)out[3] != lod.edge_level) {
            if (at_boundary)
                level_band++;
            else
                level_mismatch++;
        }
        /* The rest follows from the sectors and the edge level as in C; a
         * flipped sector count or edge level at a boundary carries over. */
        int sectors_ok = (int)out[2] == lod.sectors, edge_ok = (int)out[3] == lod.edge_level;
        if (sectors_ok && (int)out[4] != lod.paper_level)
            derived_mismatch++;
        if (edge_ok && ((int)out[5] != lod.level || (out[6] != 0.0f) != (lod.bound_holds != 0)))
            derived_mismatch++;
    }
    stat_report(&al, 0.0, 2e-6);
    printf("  %d LOD cases; sectors differing at a boundary: %ld; levels differing at a "
           "boundary: %ld\n", b.count, sectors_band, level_band);
    th_measure_le("LOD below_tolerance mismatches", (double)below_mismatch, 0.0);
    th_measure_le("LOD sector-count mismatches off a boundary", (double)sectors_mismatch, 0.0);
    th_measure_le("LOD bound-keeping level mismatches off a boundary", (double)level_mismatch,
                  0.0);
    th_measure_le("LOD paper level, capped level, bound_holds mismatches", (double)derived_mismatch,
                  0.0);

    STAT(rs, "outer-ring sector");
    STAT(as, "dr_asin");
    STAT(ac, "dr_acos");
    STAT(at, "dr_atan");
    long bk_mismatch = 0, bk_band = 0;
    for (int i = 0; i < lv.count; i++) {
        const float *in = rec_in(&lv, i), *out = rec_out(&lv, i);
        int level = (int)in[0];
        stat_check(&rs, out[0], dr_lod_ring_max_sector(level), 0, "level %d", level);
        int want = dr_lod_bound_keeping_level(in[1]);
        if ((int)out[1] != want) {
            if (near_level_boundary(in[1], want) || near_level_boundary(in[1], (int)out[1]))
                bk_band++;
            else
                bk_mismatch++;
        }
        stat_check(&as, out[2], asin(in[2]), 0, "x=%.9g", dbl(in[2]));
        stat_check(&ac, out[3], acos(in[2]), 0, "x=%.9g", dbl(in[2]));
        stat_check(&at, out[4], atan(in[3]), 0, "x=%.9g", dbl(in[3]));
    }
    stat_report(&rs, 0.0, 1e-6);
    printf("  bound-keeping levels differing at a boundary: %ld of %d\n", bk_band, lv.count);
    th_measure_le("bound-keeping level mismatches off a boundary", (double)bk_mismatch, 0.0);
    stat_report(&as, 5e-7, 0.0);
    stat_report(&ac, 5e-7, 0.0);
    stat_report(&at, 5e-7, 0.0);
    batch_free(&b);
    batch_free(&lv);
}

int main(void)
{
    gl_context *ctx = gtu_context_or_skip("gl_optics", 4, 3, 0);
    char *harness = gtu_read_text(DROPREF_GL_TEST_DIR "/optics_harness.comp");
    if (!harness) {
        gl_context_destroy(ctx);
        th_check(0, "the harness shader could not be read");
        return th_finish("gl_optics");
    }
    gl_stage_source stage = {0};
    stage.stage = GL_COMPUTE_SHADER;
    stage.name = "optics_harness.comp";
    stage.part_count = 4;
    stage.parts[0].name = "tables.glsl";
    stage.parts[0].text = gl_src_tables;
    stage.parts[1].name = "common.glsl";
    stage.parts[1].text = gl_src_common;
    stage.parts[2].name = "optics.glsl";
    stage.parts[2].text = gl_src_optics;
    stage.parts[3].name = "optics_harness.comp";
    stage.parts[3].text = harness;
    GLuint program = 0;
    dr_error err = {0};
    if (!th_check(gl_program_build(&stage, 1, NULL, 0, &program, &err) == DR_OK,
                  "building the harness: %s", err.message)) {
        free(harness);
        gl_context_destroy(ctx);
        return th_finish("gl_optics");
    }
    test_fresnel(program);
    test_refraction(program);
    test_entry(program);
    test_entry_pieces(program);
    test_shading(program);
    test_hemisphere(program);
    test_lod(program);
    glDeleteProgram(program);
    free(harness);
    gl_context_destroy(ctx);
    return th_finish("gl_optics");
}
