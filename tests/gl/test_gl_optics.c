/* test_gl_optics.c — the optics kernels of Fresnel, Snell, the view chord,
 * shading and the hemisphere (src/optics/kernels) and their GLSL
 * completions (optics.glsl), run in a compute shader
 * (tests/gl/optics_harness.comp) on dense sweeps of inputs, against the C
 * oracle (dr_optics.h), which runs the same kernels in double. The entry
 * solve and the root finder are test_gl_entry.c's, the LOD test_gl_lod.c's.
 *
 * The inputs are rounded to float first; the oracle is evaluated in double
 * on exactly those float values, so the measured differences are the
 * float evaluation's own. For every quantity the test prints the largest
 * absolute and relative difference and the input where it occurs, and
 * holds it to a threshold stated below. Discrete outcomes (TIR) must agree
 * except within a stated band around their decision boundaries, where a
 * float rounding may legitimately flip them; those cases are counted and
 * reported.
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

/* ---- Fresnel ------------------------------------------------------------ */

static void test_fresnel(GLuint program)
{
    printf("Fresnel (kernel drk_fresnel_unpolarized): n in {1.0001 .. 4}, both sides, cos_i in [0,1]\n");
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
    printf("Snell (kernel drk_refract) and the view chord (dr_view_refract on "
           "drk_view_chord_enter)\n");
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

/* ---- shading ------------------------------------------------------------ */

static void test_shading(GLuint program)
{
    printf("Table 1, diffuse and specular lobes, Bouguer-Beer (kernels drk_table1, "
           "drk_diffuse_lobe, drk_specular_lobe, drk_beer)\n");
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
    printf("hemisphere parametrisation, inverse and frame; visible cap parametrisation "
           "(kernels drk_hemisphere_*, drk_cap_offset)\n");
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

int main(void)
{
    gl_context *ctx = gtu_context_or_skip("gl_optics", 4, 3, 0);
    GLuint program = optics_harness_program();
    if (program) {
        test_fresnel(program);
        test_refraction(program);
        test_shading(program);
        test_hemisphere(program);
    }
    glDeleteProgram(program);
    gl_context_destroy(ctx);
    return th_finish("gl_optics");
}
