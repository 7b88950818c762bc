/* test_refraction.c — dr_refract and dr_view_refract against Snell's law in
 * __float128, built from angles in the plane of incidence.
 *
 * Reference: θi = atan2(|d_⊥|, −d·N), sin θt = η sin θi, θt = asin(...),
 * refracted = sin θt · ê − cos θt · N with ê the unit tangential part of d.
 * The view chord is then built geometrically: exit point P_b = N + 2 cos θt ·
 * t, exit normal P_b, second refraction at P_b by the same construction, and
 * separately the incident direction rotated by the total deviation
 * 2(θi − θt) toward the centre. Nothing is shared with src/optics.
 *
 * Error bounds: the only ill-conditioned step of a double evaluation is
 * cos θ = sqrt(1 − sin²θ) near sin²θ = 1 (critical angle, grazing exit): an
 * absolute error δ in cos² becomes ≤ 2δ/(cos + √δ) in cos.
 */
#include <float.h>
#include <math.h>
#include "quad_ref.h"
#include <stdio.h>

#include "dropref/dr_optics.h"
#include "harness.h"

__extension__ typedef __float128 quad;

static const double eps = DBL_EPSILON;

typedef struct qvec {
    quad x, y, z;
} qvec;

static qvec qv(dr_vec3 a) { qvec r = {a.x, a.y, a.z}; return r; }
static qvec qadd(qvec a, qvec b) { qvec r = {a.x + b.x, a.y + b.y, a.z + b.z}; return r; }
static qvec qscale(qvec a, quad s) { qvec r = {a.x * s, a.y * s, a.z * s}; return r; }
static quad qdot(qvec a, qvec b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
static quad qlen(qvec a) { return sqrtq(qdot(a, a)); }
static qvec qnorm(qvec a) { return qscale(a, 1 / qlen(a)); }

/* max-norm distance between a double vector and a quad one */
static double qdist(dr_vec3 a, qvec b)
{
    double dx = fabs((double)((quad)a.x - b.x));
    double dy = fabs((double)((quad)a.y - b.y));
    double dz = fabs((double)((quad)a.z - b.z));
    double m = dx > dy ? dx : dy;
    return m > dz ? m : dz;
}

static double qvdist(qvec a, qvec b)
{
    double dx = fabs((double)(a.x - b.x)), dy = fabs((double)(a.y - b.y));
    double dz = fabs((double)(a.z - b.z));
    double m = dx > dy ? dx : dy;
    return m > dz ? m : dz;
}

typedef struct ref_snell {
    int tir;
    quad cos_i, cos_t, theta_i, theta_t, sin2_t;
    qvec out;
} ref_snell;

/* Snell in the plane of incidence; d and N need not be exactly unit (they are
 * normalised here, in quad). */
static ref_snell ref_refract(qvec d, qvec N, quad eta, int clamp)
{
    ref_snell r;
    d = qnorm(d);
    N = qnorm(N);
    r.cos_i = -qdot(d, N);
    qvec perp = qadd(d, qscale(N, r.cos_i)); /* tangential part of d */
    quad sin_i = qlen(perp);
    r.theta_i = atan2q(sin_i, r.cos_i);
    quad sin_t = eta * sinq(r.theta_i);
    r.sin2_t = sin_t * sin_t;
    r.tir = sin_t > 1 && !clamp;
    if (r.tir)
        return r;
    if (sin_t > 1)
        sin_t = 1;
    r.theta_t = asinq(sin_t);
    r.cos_t = cosq(r.theta_t);
    qvec e = sin_i > 0 ? qscale(perp, 1 / sin_i) : perp; /* zero at normal incidence */
    r.out = qadd(qscale(e, sinq(r.theta_t)), qscale(N, -r.cos_t));
    return r;
}

static double bound_cos(double cos_ref, double delta)
{
    return 2.0 * delta / (cos_ref + sqrt(delta)) + 2.0 * eps;
}

/* A random unit normal and a unit direction at incidence cosine ci to it,
 * dot(d, N) ≤ 0 checked in quad by the caller. */
static void make_pair(th_rng *rng, double ci, dr_vec3 *d, dr_vec3 *N)
{
    double z = 2 * th_uniform(rng) - 1, ph = 6.283185307179586 * th_uniform(rng);
    double s = sqrt(1 - z * z);
    dr_vec3 n = {s * cos(ph), s * sin(ph), z};
    /* a tangent: Gram–Schmidt of a random vector */
    dr_vec3 a = {2 * th_uniform(rng) - 1, 2 * th_uniform(rng) - 1, 2 * th_uniform(rng) - 1};
    double an = a.x * n.x + a.y * n.y + a.z * n.z;
    dr_vec3 e = {a.x - an * n.x, a.y - an * n.y, a.z - an * n.z};
    double el = sqrt(e.x * e.x + e.y * e.y + e.z * e.z);
    e.x /= el, e.y /= el, e.z /= el;
    double si = sqrt(1 - ci * ci);
    dr_vec3 dd = {-ci * n.x + si * e.x, -ci * n.y + si * e.y, -ci * n.z + si * e.z};
    double dl = sqrt(dd.x * dd.x + dd.y * dd.y + dd.z * dd.z);
    dd.x /= dl, dd.y /= dl, dd.z /= dl;
    *d = dd;
    *N = n;
}

/* ---------------------------------------------------------------- */

typedef struct refr_stats {
    double ratio, max_err;
    long cases, tir, band;
} refr_stats;

static int printed;

static void check_refract(dr_vec3 d, dr_vec3 N, double eta, refr_stats *st)
{
    const dr_vec3 sentinel = {12345.0, -6789.0, 42.0};
    dr_vec3 out = sentinel;
    int ret = dr_refract(d, N, eta, &out);
    ref_snell ref = ref_refract(qv(d), qv(N), eta, 0);
    double delta = 4.0 * eps * (1.0 + eta * eta);
    int band = fabsq(ref.sin2_t - 1) <= delta;
    st->cases++;
    th_check(ret == 0 || ret == 1, "dr_refract returned %d (not 0 or 1)", ret);
    if (band)
        st->band++;
    if (!band && ret != !ref.tir) {
        th_check(0, "dr_refract TIR mismatch eta=%.17g cos_i=%.17g: ret %d ref tir %d", eta,
                 (double)ref.cos_i, ret, ref.tir);
        return;
    }
    if (ret == 0) {
        st->tir++;
        th_check(out.x == sentinel.x && out.y == sentinel.y && out.z == sentinel.z,
                 "dr_refract wrote *out on TIR");
        return;
    }
    if (band)
        ref = ref_refract(qv(d), qv(N), eta, 1);
    /* components: η·d (one rounding each, ≤ η eps) and (η cos_i − cos_t)·N
     * (a few roundings, ≤ (2η + 2) eps) plus the cos_t error. */
    double b = (6.0 + 4.0 * eta) * eps + bound_cos((double)ref.cos_t, delta);
    double e = qdist(out, ref.out);
    if (e > st->max_err)
        st->max_err = e;
    if (e / b > st->ratio)
        st->ratio = e / b;
    if (e > b && printed++ < 10)
        th_check(0, "dr_refract eta=%.17g cos_i=%.17g: error %.3g > bound %.3g", eta,
                 (double)ref.cos_i, e, b);
}

/* ---------------------------------------------------------------- */

typedef struct view_stats {
    double ci, ct, chord, inside, sphere, sphere_d, normal, exit, exit_rot, unit, ref_rot;
    double unit_ratio;
    long cases, skipped;
} view_stats;

#define UPD(m, v) do { double v_ = (v); if (v_ > (m)) (m) = v_; } while (0)

static void check_view(double n, dr_vec3 d, dr_vec3 N, view_stats *st)
{
    qvec dq = qnorm(qv(d)), Nq = qnorm(qv(N));
    if (qdot(qv(d), qv(N)) > 0) {
        st->skipped++;
        return;
    }
    st->cases++;
    dr_view_chord vc = dr_view_refract(n, d, N);

    /* reference: first refraction, from outside, η = 1/n */
    quad nq = n;
    ref_snell f = ref_refract(dq, Nq, 1 / nq, 0);
    if (f.tir) { /* impossible: η < 1 */
        th_check(0, "reference TIR from outside?");
        return;
    }
    quad chord = 2 * f.cos_t;
    qvec pb = qadd(Nq, qscale(f.out, chord));
    qvec nb = qnorm(pb);
    /* second refraction, from inside: the normal facing the ray is −n_b */
    ref_snell g = ref_refract(f.out, qscale(nb, -1), nq, 1);
    /* the rotation form: d turned by 2(θi − θt) toward w = unit(−N + (N·d) d) */
    quad dev = 2 * (f.theta_i - f.theta_t);
    qvec w = qadd(qscale(Nq, -1), qscale(dq, qdot(Nq, dq)));
    quad wl = qlen(w);
    qvec rot = dq;
    if (wl > 0)
        rot = qadd(qscale(dq, cosq(dev)), qscale(w, sinq(dev) / wl));
    /* The quad second Snell itself loses accuracy at a grazing exit (cos of
     * the exit angle = cos_i from sqrt(1 − sin²) with a 1e-34 error in sin²),
     * so the two reference forms are compared under the same conditioned
     * bound, with quad's δ = 1e-32. */
    UPD(st->ref_rot, qvdist(rot, g.out) / (2e-32 / ((double)f.cos_i + 1e-16) + 1e-32));

    double eta = 1.0 / n;
    double delta1 = 4.0 * eps * (1.0 + eta * eta);
    double bct = bound_cos((double)f.cos_t, delta1);
    double bin = (6.0 + 4.0 * eta) * eps + bct;

    double e_ci = fabs((double)((quad)vc.cos_i - f.cos_i));
    double e_ct = fabs((double)((quad)vc.cos_t - f.cos_t));
    double e_chord = fabs(vc.chord - 2.0 * vc.cos_t);
    double e_in = qdist(vc.inside_dir, f.out);
    /* the caller's exit point, evaluated exactly from the returned doubles */
    qvec p = qadd(qv(N), qscale(qv(vc.inside_dir), vc.chord));
    double e_sph = fabs((double)(qlen(p) - 1));
    /* and as a caller would compute it, in double */
    dr_vec3 pd = {N.x + vc.chord * vc.inside_dir.x, N.y + vc.chord * vc.inside_dir.y,
                  N.z + vc.chord * vc.inside_dir.z};
    double e_sph_d = fabs((double)(qlen(qv(pd)) - 1));
    double e_nrm = qdist(vc.exit_normal, p);
    double e_exit = qdist(vc.exit_dir, g.out);
    double e_rot = qdist(vc.exit_dir, rot);
    double e_unit = fabs((double)(qlen(qv(vc.exit_dir)) - 1));

    /* exit: cos of the exit angle equals cos_i; sin² there = n²(1 − c²) with
     * c = inside·n_b carrying the inside-direction error ε: δ2 = 4 eps (1+n²)
     * + 2 n² ε; the tangential part carries n ε. */
    double delta2 = 4.0 * eps * (1.0 + n * n) + 2.0 * n * n * (bin + 8 * eps);
    double bexit = bound_cos((double)f.cos_i, delta2) + n * (bin + 8 * eps) + 8 * eps;

    double r_ci = e_ci / (4 * eps);
    double r_ct = e_ct / bct;
    double r_chord = e_chord / (4 * eps);
    double r_in = e_in / bin;
    double r_sph = e_sph / (8 * eps);
    double r_nrm = e_nrm / (8 * eps);
    double r_exit = e_exit / bexit;
    double r_rot = e_rot / bexit;
    /* |exit|² = n²|t|² − 2n(n c − c')(t·n_b) + (n c − c')² sums terms of size n²
     * to 1: a few roundings of relative eps/2 on each, ≈ 3 n² eps on |exit|
     * (+ 4 eps for the rest, and a clamp of sin² ≤ 1 moves it by ≤ δ). */
    double r_unit = e_unit / ((4.0 + 3.0 * n * n) * eps);
    UPD(st->ci, r_ci);
    UPD(st->ct, r_ct);
    UPD(st->chord, r_chord);
    UPD(st->inside, r_in);
    UPD(st->sphere, e_sph);
    UPD(st->sphere_d, e_sph_d);
    UPD(st->normal, e_nrm);
    UPD(st->exit, r_exit);
    UPD(st->exit_rot, r_rot);
    UPD(st->unit, e_unit);
    UPD(st->unit_ratio, r_unit);
    int finite = isfinite(vc.exit_dir.x) && isfinite(vc.exit_dir.y) && isfinite(vc.exit_dir.z);
    int ok = r_ci <= 1 && r_ct <= 1 && r_chord <= 1 && r_in <= 1 && r_sph <= 1 && r_nrm <= 1 &&
             r_exit <= 1 && r_rot <= 1 && r_unit <= 1 && finite;
    if (!ok && printed++ < 10)
        th_check(0, "view n=%.17g cos_i=%.17g: err/bound ci %.3g ct %.3g chord %.3g inside "
                    "%.3g sphere %.3g normal %.3g exit %.3g rot %.3g unit %.3g finite %d",
                 n, (double)f.cos_i, r_ci, r_ct, r_chord, r_in, r_sph, r_nrm, r_exit, r_rot,
                 r_unit, finite);
    else if (!ok)
        th_check(0, "view n=%.17g cos_i=%.17g failed", n, (double)f.cos_i);
}

static const double indices[] = {1.000000001, 1.33, 1.5, 2.0, 4.0};
enum { N_INDICES = sizeof indices / sizeof indices[0] };

int main(void)
{
    /* ---- dr_view_refract ---- */
    view_stats all = {0};
    double worst_ratio_exit = 0, worst_unit_ratio = 0;
    for (int k = 0; k < N_INDICES; k++) {
        double n = indices[k];
        view_stats st = {0};
        /* exact grazing incidence with axis vectors (cos_i = 0 exactly) and
         * exact normal incidence */
        dr_vec3 ax[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
        for (int a = 0; a < 3; a++)
            for (int b = 0; b < 3; b++) {
                if (a == b)
                    continue;
                dr_vec3 N = ax[a], d = ax[b];
                check_view(n, d, N, &st);
                dr_vec3 mN = {-N.x, -N.y, -N.z};
                check_view(n, d, mN, &st);
                dr_vec3 md = {-N.x, -N.y, -N.z};
                check_view(n, md, N, &st);
            }
        static const double special[] = {0.0, 1e-300, 1e-100, 1e-16, 1e-12, 1e-8, 1e-6, 1e-4,
                                         1e-2, 0.5, 1 - 1e-8, 1 - 1e-16, 1.0};
        for (size_t i = 0; i < sizeof special / sizeof special[0]; i++) {
            for (int r = 0; r < 20; r++) {
                th_rng rng = th_rng_seeded(7000000ull + 1000ull * i + (unsigned long long)r);
                dr_vec3 d, N;
                make_pair(&rng, special[i], &d, &N);
                check_view(n, d, N, &st);
            }
        }
        for (int i = 0; i <= 20000; i++) {
            unsigned long long seed = 100000ull * (unsigned long long)(k + 1) + (unsigned long long)i;
            th_rng rng = th_rng_seeded(seed);
            dr_vec3 d, N;
            make_pair(&rng, i / 20000.0, &d, &N);
            int before = th_failures;
            check_view(n, d, N, &st);
            if (th_failures != before)
                printf("  (seed %llu)\n", seed);
        }
        for (int i = 0; i < 20000; i++) {
            unsigned long long seed = 900000ull * (unsigned long long)(k + 1) + (unsigned long long)i;
            th_rng rng = th_rng_seeded(seed);
            double u = th_uniform(&rng);
            double ci = (i & 1) ? u : pow(10.0, -12.0 * u); /* log-dense toward grazing */
            dr_vec3 d, N;
            make_pair(&rng, ci, &d, &N);
            int before = th_failures;
            check_view(n, d, N, &st);
            if (th_failures != before)
                printf("  (seed %llu)\n", seed);
        }
        printf("n=%-12.10g cases %ld (skipped %ld with d·N > 0 after rounding): max err/bound "
               "cos_i %.3g cos_t %.3g chord %.3g inside %.3g exit %.3g exit-vs-rotation %.3g; "
               "| |P_b|-1 | %.3g (double %.3g), |exit_normal - P_b| %.3g, | |exit|-1 | %.3g\n",
               n, st.cases, st.skipped, st.ci, st.ct, st.chord, st.inside, st.exit, st.exit_rot,
               st.sphere, st.sphere_d, st.normal, st.unit);
        UPD(all.ci, st.ci);
        UPD(all.ct, st.ct);
        UPD(all.chord, st.chord);
        UPD(all.inside, st.inside);
        UPD(all.sphere, st.sphere);
        UPD(all.sphere_d, st.sphere_d);
        UPD(all.normal, st.normal);
        UPD(all.exit, st.exit);
        UPD(all.exit_rot, st.exit_rot);
        UPD(all.unit, st.unit);
        UPD(all.ref_rot, st.ref_rot);
        UPD(worst_ratio_exit, st.exit);
        UPD(worst_unit_ratio, st.unit_ratio);
    }
    /* the two reference constructions of the exit direction agree */
    th_measure_le("reference: second Snell vs rotation (quad) / quad bound", all.ref_rot, 1.0);
    th_measure_le("view: |cos_i - ref| / 4 eps", all.ci, 1.0);
    th_measure_le("view: |cos_t - ref| / bound (2δ/(cos_t+√δ)+2eps)", all.ct, 1.0);
    th_measure_le("view: |chord - 2 cos_t| / 4 eps", all.chord, 1.0);
    th_measure_le("view: |inside_dir - ref| / bound", all.inside, 1.0);
    /* |P|² − 1 = chord (2 N·t + chord |t|²) vanishes up to a few roundings of
     * unit-sized terms, and N itself is unit to ≈ eps: 8 eps. */
    th_measure_le("view: max | |P_f + chord*inside| - 1 | (exact sum)", all.sphere, 8 * eps);
    th_measure_le("view: max | |P_b| - 1 | with P_b summed in double", all.sphere_d, 8 * eps);
    th_measure_le("view: max |exit_normal - P_b| (component)", all.normal, 8 * eps);
    th_measure_le("view: |exit_dir - ref second Snell| / bound", all.exit, 1.0);
    th_measure_le("view: |exit_dir - d rotated by 2(θi−θt)| / bound", all.exit_rot, 1.0);
    /* never TIR at the exit: the exit direction stays a finite unit vector
     * even at grazing incidence (limit (4 + 3n²) eps, see check_view) */
    printf("view: max | |exit_dir| - 1 | = %.3g (%.3g eps)\n", all.unit, all.unit / eps);
    th_measure_le("view: max | |exit_dir| - 1 | / ((4 + 3 n^2) eps)", worst_unit_ratio, 1.0);

    /* ---- dr_refract ---- */
    refr_stats rs = {0};
    static const double etas[] = {1.0 / 1.000000001, 1.000000001, 1 / 1.33, 1.33, 1 / 1.5, 1.5,
                                  0.5, 2.0, 0.25, 4.0, 1.0};
    for (size_t k = 0; k < sizeof etas / sizeof etas[0]; k++) {
        double eta = etas[k];
        double cc = eta > 1 ? (double)sqrtq(1 - 1 / ((quad)eta * (quad)eta)) : 0;
        for (int i = 0; i < 20000; i++) {
            unsigned long long seed = 5000000ull * (k + 1) + (unsigned long long)i;
            th_rng rng = th_rng_seeded(seed);
            double u = th_uniform(&rng), ci;
            switch (i % 4) {
            case 0: ci = u; break;
            case 1: ci = pow(10.0, -12.0 * u); break;
            case 2: ci = cc * (1 + (2 * u - 1) * 1e-6); break; /* around critical */
            default: ci = 1 - pow(10.0, -16.0 * u); break;
            }
            if (ci > 1)
                ci = 1;
            if (ci < 0)
                ci = 0;
            dr_vec3 d, N;
            make_pair(&rng, ci, &d, &N);
            if (qdot(qv(d), qv(N)) > 0)
                continue;
            int before = th_failures;
            check_refract(d, N, eta, &rs);
            if (th_failures != before)
                printf("  (seed %llu)\n", seed);
        }
        /* axis-aligned exact cases: normal incidence and grazing */
        dr_vec3 z = {0, 0, 1}, mz = {0, 0, -1}, x = {1, 0, 0};
        check_refract(mz, z, eta, &rs);
        check_refract(x, z, eta, &rs);
        /* exact grazing from a denser medium is TIR, from a rarer one not */
        dr_vec3 out = {0, 0, 0};
        int ret = dr_refract(x, z, eta, &out);
        th_check(eta > 1 ? ret == 0 : ret == 1, "grazing dr_refract eta=%.17g returned %d",
                 eta, ret);
        /* normal incidence goes straight through: exact */
        ret = dr_refract(mz, z, eta, &out);
        th_check(ret == 1 && out.x == 0 && out.y == 0 && fabs(out.z + 1) <= eps,
                 "normal incidence eta=%.17g: ret %d out (%.17g %.17g %.17g)", eta, ret, out.x,
                 out.y, out.z);
    }
    printf("dr_refract: %ld cases, %ld TIR, %ld in the rounding band at the critical angle; "
           "max abs error %.3g\n", rs.cases, rs.tir, rs.band, rs.max_err);
    th_check(rs.tir > 1000, "too few TIR cases exercised (%ld)", rs.tir);
    th_measure_le("dr_refract: max |out - ref| / bound", rs.ratio, 1.0);
    return th_finish("test_refraction");
}
