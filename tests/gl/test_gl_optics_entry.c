/* test_gl_optics_entry.c — the GLSL entry-point solve against the C oracle
 * (gl_optics_program.h): the paths and their count, away from the ends of
 * the monotonic pieces where a float rounding may add or drop a path
 * (counted and reported), the K-step solve, and the pieces: the quartic f,
 * the residual g, the turning point and the deviation. */
#include "gl_optics_program.h"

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


int main(void)
{
    static const gl_optics_part parts[] = {test_entry, test_entry_pieces};
    return gl_optics_main("gl_optics_entry", parts, sizeof parts / sizeof parts[0]);
}
