/* test_fresnel.c — dr_fresnel_unpolarized against the Fresnel equations
 * evaluated in __float128.
 *
 * The reference is written from the textbook equations (s and p reflection
 * amplitudes; transmittance from the transmission amplitudes times the
 * beam-area factor n2 cos_t / (n1 cos_i)) and shares no code with src/optics.
 * Every error bound is derived from how the inputs condition the result:
 * cos_t = sqrt(1 − η²(1 − cos_i²)) loses accuracy near the critical angle
 * (an absolute error δ in cos_t² becomes ≈ δ / (2 cos_t) in cos_t), and that
 * error reaches r and t through ∂r/∂cos_t, which the reference computes.
 */
#include <float.h>
#include <math.h>
#include "quad_ref.h"
#include <stdio.h>

#include "dropref/dr_optics.h"
#include "harness.h"

__extension__ typedef __float128 quad;

static const double eps = DBL_EPSILON; /* 2^-52, one ulp of 1 */

typedef struct ref_fresnel {
    quad rs, rp, r;
    quad t;       /* from the transmission amplitudes */
    quad cos_t;   /* 0 on TIR */
    quad sin2_t;  /* η² (1 − cos_i²): > 1 means TIR */
    quad drdct;   /* |∂r/∂cos_t| at this cos_t (and at cos_t = lo, see below) */
    int tir;
} ref_fresnel;

/* |∂rs/∂cos_t|, |∂rp/∂cos_t| and |∂r/∂cos_t| (returned) for given incidence
 * and transmission cosines. */
static quad ref_dr_dct_parts(quad n1, quad n2, quad ci, quad ct, quad *drs, quad *drp)
{
    quad a = n1 * ci, b = n2 * ct; /* s: (a − b)/(a + b) */
    quad c = n2 * ci, e = n1 * ct; /* p: (c − e)/(c + e) */
    quad xs = (a - b) / (a + b), xp = (c - e) / (c + e);
    quad ds = 2 * xs * (-2 * a * n2 / ((a + b) * (a + b)));
    quad dp = 2 * xp * (-2 * c * n1 / ((c + e) * (c + e)));
    *drs = fabsq(ds);
    *drp = fabsq(dp);
    return fabsq((ds + dp) / 2);
}

static quad ref_dr_dct(quad n1, quad n2, quad ci, quad ct)
{
    quad a, b;
    return ref_dr_dct_parts(n1, n2, ci, ct, &a, &b);
}

/* side: 0 = from outside (n1 = 1, n2 = n), 1 = from inside (n1 = n, n2 = 1).
 * clamp_tir: treat η²(1−cos_i²) > 1 as cos_t = 0 instead of TIR (used inside
 * the rounding band at the critical angle, where both answers are honest; at
 * cos_t = 0 the formulas give rs = rp = 1, t = 0, continuous with TIR). */
static ref_fresnel ref_eval(double n_d, double ci_d, int side, int clamp_tir)
{
    ref_fresnel f;
    quad n = n_d, ci = ci_d;
    quad n1 = side ? n : 1, n2 = side ? 1 : n;
    quad eta = n1 / n2;
    f.sin2_t = eta * eta * (1 - ci * ci);
    if (f.sin2_t > 1 && !clamp_tir) {
        f.rs = f.rp = f.r = 1;
        f.t = 0;
        f.cos_t = 0;
        f.tir = 1;
        f.drdct = 0;
        return f;
    }
    f.tir = 0;
    f.cos_t = f.sin2_t >= 1 ? 0 : sqrtq(1 - f.sin2_t);
    quad ct = f.cos_t;
    quad a = n1 * ci, b = n2 * ct;
    quad c = n2 * ci, e = n1 * ct;
    quad xs = (a - b) / (a + b), xp = (c - e) / (c + e);
    f.rs = xs * xs;
    f.rp = xp * xp;
    f.r = (f.rs + f.rp) / 2;
    /* Transmission amplitudes t_s = 2 n1 cos_i / (n1 cos_i + n2 cos_t),
     * t_p = 2 n1 cos_i / (n2 cos_i + n1 cos_t); power T = (n2 cos_t)/(n1 cos_i)
     * · t², written without the division so cos_i = 0 gives T = 0. */
    quad ts = 2 * a / (a + b), tp = 2 * n1 * ci / (c + e);
    quad Ts = ci > 0 ? (n2 * ct) / (n1 * ci) * ts * ts : 0;
    quad Tp = ci > 0 ? (n2 * ct) / (n1 * ci) * tp * tp : 0;
    f.t = (Ts + Tp) / 2;
    f.drdct = ref_dr_dct(n1, n2, ci, ct);
    return f;
}

/* Absolute error allowed on cos_t² by a double evaluation of
 * 1 − η²(1 − cos_i²): η rounded (relative u), cos_i² rounded (≤ u), the
 * difference and the product rounded: a handful of u = eps/2 per term, with
 * the η² term scaled by η². 4 eps (1 + η²) covers it with margin ~2. */
static double delta_ct2(double n, int side)
{
    double eta = side ? n : 1.0 / n;
    return 4.0 * eps * (1.0 + eta * eta);
}

/* |√(A+δ') − √A| ≤ min(δ/√A, √δ) ≤ 2δ / (√A + √δ) for |δ'| ≤ δ. */
static double bound_ct(double ct_ref, double delta)
{
    return 2.0 * delta / (ct_ref + sqrt(delta)) + 2.0 * eps;
}

typedef struct sweep_stats {
    double max_rs, max_rp, max_r, max_t, max_ct;         /* abs error */
    double ratio_rs, ratio_rp, ratio_r, ratio_t, ratio_ct; /* error / bound */
    double max_well_r, max_well_t, max_well_ct;          /* where cos_t ≥ 0.5 */
    double well_n, well_ci;                              /* worst such case */
    int well_side;
    double max_sum;                                      /* |r + t − 1| */
    double max_ref_selfcheck;                            /* |T_amp − (1 − R)| */
    long cases, tir_cases, band_cases;
} sweep_stats;

static int failures_printed;

static void check_one(double n, double ci, int side, sweep_stats *s)
{
    dr_fresnel f = dr_fresnel_unpolarized(n, ci, side ? DR_FROM_INSIDE : DR_FROM_OUTSIDE);
    ref_fresnel ref = ref_eval(n, ci, side, 0);
    double delta = delta_ct2(n, side);
    int in_band = fabsq(ref.sin2_t - 1) <= delta;
    s->cases++;

    /* Classification: outside the rounding band it must agree. */
    if (!in_band && f.tir != ref.tir) {
        th_check(0, "tir mismatch n=%.17g cos_i=%.17g side=%d: impl %d ref %d", n, ci,
                 side, f.tir, ref.tir);
        return;
    }
    if (in_band)
        s->band_cases++;
    if (f.tir) {
        s->tir_cases++;
        int ok = f.r == 1.0 && f.t == 0.0 && f.rs == 1.0 && f.rp == 1.0 && f.cos_t == 0.0 &&
                 f.tir == 1;
        if (!th_check(ok, "TIR values n=%.17g cos_i=%.17g: r=%.17g t=%.17g rs=%.17g "
                          "rp=%.17g cos_t=%.17g tir=%d", n, ci, f.r, f.t, f.rs, f.rp,
                      f.cos_t, f.tir))
            return;
        return;
    }
    if (f.tir != 0)
        th_check(0, "tir flag not 0/1: %d", f.tir);
    if (in_band)
        ref = ref_eval(n, ci, side, 1);

    double ct_ref = (double)ref.cos_t;
    double bct = bound_ct(ct_ref, delta);
    /* ∂r/∂cos_t varies over [cos_t − bct, cos_t]; take the larger of both ends. */
    quad n1 = side ? (quad)n : 1, n2 = side ? 1 : (quad)n;
    double lo = ct_ref - bct > 0 ? ct_ref - bct : 0;
    quad s1, p1, s2, p2;
    double d1 = (double)ref_dr_dct_parts(n1, n2, ci, ct_ref, &s1, &p1);
    double d2 = (double)ref_dr_dct_parts(n1, n2, ci, lo, &s2, &p2);
    double dmax = d1 > d2 ? d1 : d2;
    double dsmax = (double)(s1 > s2 ? s1 : s2), dpmax = (double)(p1 > p2 ? p1 : p2);
    /* 8 eps: the double evaluation of the squared amplitude ratios (a few
     * roundings each, values ≤ 1), plus the propagated cos_t error. */
    double br = 8.0 * eps + 1.5 * dmax * bct;

    double ers = fabs((double)((quad)f.rs - ref.rs));
    double erp = fabs((double)((quad)f.rp - ref.rp));
    double er = fabs((double)((quad)f.r - ref.r));
    double et = fabs((double)((quad)f.t - ref.t));
    double ect = fabs((double)((quad)f.cos_t - ref.cos_t));
    /* rs and rp with their own derivatives (near Brewster's angle ∂rs and ∂rp
     * have opposite signs and partly cancel in r) */
    double brs = 8.0 * eps + 1.5 * dsmax * bct;
    double brp = 8.0 * eps + 1.5 * dpmax * bct;
    double sum = fabs((double)((quad)f.r + (quad)f.t - 1));
    double self = fabs((double)(ref.t - (1 - ref.r)));

#define UPD(m, v) if ((v) > (m)) (m) = (v)
    UPD(s->max_rs, ers);
    UPD(s->max_rp, erp);
    UPD(s->max_r, er);
    UPD(s->max_t, et);
    UPD(s->max_ct, ect);
    UPD(s->ratio_rs, ers / brs);
    UPD(s->ratio_rp, erp / brp);
    UPD(s->ratio_r, er / br);
    UPD(s->ratio_t, et / br);
    UPD(s->ratio_ct, ect / bct);
    UPD(s->max_sum, sum);
    UPD(s->max_ref_selfcheck, self);
    if (ct_ref >= 0.5) {
        if (er > s->max_well_r) {
            s->well_n = n;
            s->well_ci = ci;
            s->well_side = side;
        }
        UPD(s->max_well_r, er);
        UPD(s->max_well_t, et);
        UPD(s->max_well_ct, ect);
    }
#undef UPD
    int ok = ers <= brs && erp <= brp && er <= br && et <= br && ect <= bct && sum <= 8 * eps &&
             isfinite(f.r) && isfinite(f.t);
    if (!ok && failures_printed < 20) {
        failures_printed++;
        th_check(0, "n=%.17g cos_i=%.17g side=%d: rs %.17g (ref %.17g) rp %.17g (ref %.17g) "
                    "r %.17g (ref %.17g, bound %.3g) t %.17g (ref %.17g) cos_t %.17g (ref %.17g, "
                    "bound %.3g) r+t-1 %.3g",
                 n, ci, side, f.rs, (double)ref.rs, f.rp, (double)ref.rp, f.r, (double)ref.r, br,
                 f.t, (double)ref.t, f.cos_t, (double)ref.cos_t, bct, sum);
    }
}

static const double indices[] = {1.000000001, 1.0001, 1.33, 1.5, 2.0, 2.4, 4.0};
enum { N_INDICES = sizeof indices / sizeof indices[0] };

/* The incidence cosines of one sweep: special values, a dense uniform grid,
 * values accumulating at 1, and both sides of the critical cosine. */
static void sweep(double n, int side, sweep_stats *s, unsigned long long seed_base)
{
    static const double special[] = {0.0, DBL_TRUE_MIN, DBL_MIN, 1e-300, 1e-200, 1e-100,
                                     1e-30, 1e-20, 1e-16, 1e-12, 1e-8, 1e-4, 1e-2, 0.5, 1.0};
    for (size_t i = 0; i < sizeof special / sizeof special[0]; i++)
        check_one(n, special[i], side, s);
    for (int i = 0; i <= 20000; i++)
        check_one(n, i / 20000.0, side, s);
    for (int k = 1; k <= 53; k++)
        check_one(n, 1.0 - ldexp(1.0, -k), side, s);
    /* The critical cosine √(1 − 1/n²) exists from inside; from outside the
     * same cosine is probed too (nothing special happens there). */
    double cc = (double)sqrtq(1 - 1 / ((quad)n * (quad)n));
    double up = cc, down = cc;
    for (int k = 0; k < 64; k++) {
        check_one(n, up, side, s);
        check_one(n, down, side, s);
        up = nextafter(up, 2.0);
        down = nextafter(down, 0.0);
    }
    for (int j = 1; j <= 15; j++) {
        double f = pow(10.0, -j);
        if (cc * (1 + f) <= 1.0)
            check_one(n, cc * (1 + f), side, s);
        check_one(n, cc * (1 - f), side, s);
    }
    for (int i = 0; i < 20000; i++) {
        unsigned long long seed = seed_base + (unsigned long long)i;
        th_rng rng = th_rng_seeded(seed);
        double u = th_uniform(&rng);
        /* Half uniform, half log-uniform toward 0. */
        double ci = (i & 1) ? u : pow(10.0, -16.0 * u);
        check_one(n, ci, side, s);
    }
}

/* Bisection for the transmitting/TIR boundary of the implementation inside
 * [lo, hi] where lo is TIR and hi transmits; returns the transmitting side. */
static double impl_critical(double n, double lo, double hi)
{
    for (int it = 0; it < 200; it++) {
        double mid = lo + (hi - lo) / 2;
        if (mid <= lo || mid >= hi)
            break;
        if (dr_fresnel_unpolarized(n, mid, DR_FROM_INSIDE).tir)
            lo = mid;
        else
            hi = mid;
    }
    return hi;
}

int main(void)
{
    sweep_stats all = {0};
    for (int side = 0; side < 2; side++) {
        for (int k = 0; k < N_INDICES; k++) {
            sweep_stats s = {0};
            sweep(indices[k], side, &s, 1000000ull * (unsigned long long)(2 * k + side + 1));
            printf("n=%-12.10g side=%-7s cases %6ld  tir %5ld  band %3ld  max|dr| %.3g  "
                   "max|dt| %.3g  max|dcos_t| %.3g  max err/bound r %.3g t %.3g cos_t %.3g\n",
                   indices[k], side ? "inside" : "outside", s.cases, s.tir_cases, s.band_cases,
                   s.max_r, s.max_t, s.max_ct, s.ratio_r, s.ratio_t, s.ratio_ct);
#define MX(f) if (s.f > all.f) all.f = s.f
            MX(max_rs); MX(max_rp); MX(max_r); MX(max_t); MX(max_ct);
            MX(ratio_rs); MX(ratio_rp); MX(ratio_r); MX(ratio_t); MX(ratio_ct);
            if (s.max_well_r > all.max_well_r) {
                all.well_n = s.well_n;
                all.well_ci = s.well_ci;
                all.well_side = s.well_side;
            }
            MX(max_well_r); MX(max_well_t); MX(max_well_ct); MX(max_sum);
            MX(max_ref_selfcheck);
#undef MX
            all.cases += s.cases;
            all.tir_cases += s.tir_cases;
        }
    }
    printf("all sweeps: %ld cases, %ld TIR\n", all.cases, all.tir_cases);
    printf("(absolute errors, all cases: rs %.3g rp %.3g r %.3g t %.3g cos_t %.3g;\n"
           " these include the critical-angle loss of cos_t, bounded per case below)\n",
           all.max_rs, all.max_rp, all.max_r, all.max_t, all.max_ct);
    /* The reference's two forms of T agree to quad rounding: it is a check of
     * the reference itself. */
    th_measure_le("reference |T_amplitudes - (1 - R)| (quad)", all.max_ref_selfcheck, 1e-28);
    /* Per case: error ≤ bound, bound = 8 eps + 1.5 |∂r/∂cos_t| · bound(cos_t)
     * with bound(cos_t) = 2δ/(cos_t + √δ) + 2 eps, δ = 4 eps (1 + η²). */
    th_measure_le("max |rs - ref| / bound(rs)", all.ratio_rs, 1.0);
    th_measure_le("max |rp - ref| / bound(rp)", all.ratio_rp, 1.0);
    th_measure_le("max |r - ref| / bound(r)", all.ratio_r, 1.0);
    th_measure_le("max |t - ref| / bound(t)", all.ratio_t, 1.0);
    th_measure_le("max |cos_t - ref| / bound(cos_t)", all.ratio_ct, 1.0);
    /* Where cos_t ≥ 0.5 the problem is well conditioned: the cos_t² error of
     * ≈ η² eps/2 (η² ≤ 16) becomes ≤ 8 eps in cos_t, and |∂r/∂cos_t| ≤ ~2
     * there: 16 eps absolute for all three (a summary of the per-case bound). */
    printf("(worst well-conditioned r: n=%.17g cos_i=%.17g side=%d)\n", all.well_n,
           all.well_ci, all.well_side);
    th_measure_le("well conditioned (cos_t >= 0.5): max |r - ref|", all.max_well_r, 16 * eps);
    th_measure_le("well conditioned (cos_t >= 0.5): max |t - ref|", all.max_well_t, 16 * eps);
    th_measure_le("well conditioned (cos_t >= 0.5): max |cos_t - ref|", all.max_well_ct,
                  16 * eps);
    /* r and t come from the same amplitudes; ~10 roundings of size eps/2 on
     * terms ≤ 1: 8 eps. */
    th_measure_le("max |r + t - 1| (units: 1)", all.max_sum, 8 * eps);
    printf("  = %.3g eps\n", all.max_sum / eps);

    /* Normal incidence: r = ((n − 1)/(n + 1))² on both sides. (1 − n) is exact
     * (Sterbenz) and a few roundings on the ratio and its square give 8 eps
     * relative; cos_t = 1 may itself carry an ulp (eps/2) when the
     * implementation does not reach it exactly, which moves the amplitude
     * x = (n−1)/(n+1) by ≈ eps/4 absolute and r = x² by ≈ |x| eps/2: the bound
     * is 8 eps r + 2 eps |x|. */
    {
        double worst = 0, worst_rel = 0, worst_rel_n = 0;
        int worst_rel_side = 0;
        static const double more[] = {1.000000001, 1.0001, 1.33, 1.5, 2.0, 2.4, 4.0, 1.0,
                                      1.2345678901234, 3.0, 10.0};
        for (size_t k = 0; k < sizeof more / sizeof more[0]; k++) {
            quad n = more[k];
            quad x = (n - 1) / (n + 1), ref = x * x;
            for (int side = 0; side < 2; side++) {
                dr_fresnel f = dr_fresnel_unpolarized(more[k], 1.0,
                                                      side ? DR_FROM_INSIDE : DR_FROM_OUTSIDE);
                double e = fabs((double)((quad)f.r - ref));
                double b = 8 * eps * (double)ref + 2 * eps * (double)fabsq(x);
                double rel = ref > 0 ? e / (double)ref : e;
                if (b > 0 ? e / b > worst : e > 0)
                    worst = b > 0 ? e / b : HUGE_VAL;
                if (rel > worst_rel) {
                    worst_rel = rel;
                    worst_rel_n = more[k];
                    worst_rel_side = side;
                }
                th_check(fabs((double)((quad)f.t - (1 - ref))) <= 4 * eps,
                         "normal incidence t n=%.17g side %d: %.17g vs %.17g", more[k], side,
                         f.t, (double)(1 - ref));
                th_check(f.cos_t == 1.0 || fabs(f.cos_t - 1.0) <= eps,
                         "normal incidence cos_t n=%.17g: %.17g", more[k], f.cos_t);
                th_check(f.tir == 0, "TIR at normal incidence n=%.17g", more[k]);
            }
        }
        printf("normal incidence: max relative error %.3g (%.3g eps) at n=%.17g side=%d\n",
               worst_rel, worst_rel / eps, worst_rel_n, worst_rel_side);
        th_measure_le("normal incidence: max |r - ((n-1)/(n+1))^2| / bound", worst, 1.0);
    }

    /* Continuity at the critical angle (inside): the implementation's own
     * TIR/transmit boundary, found by bisection; the jump is 1 − r on the
     * transmitting side of it. The limit is the reference's 1 − r at that
     * cosine plus the conditioned bound there (1 − r ∝ cos_t ∝ √(cos_i − cos_c)
     * so a double cannot get closer than ≈ |∂r/∂cos_t| · √δ). */
    {
        double worst_ratio = 0, worst_jump = 0;
        for (int k = 0; k < N_INDICES; k++) {
            double n = indices[k];
            double cc = (double)sqrtq(1 - 1 / ((quad)n * (quad)n));
            double lo = cc * (1 - 1e-4), hi = cc * (1 + 1e-4);
            if (lo <= 0)
                lo = 0;
            if (!th_check(dr_fresnel_unpolarized(n, lo, DR_FROM_INSIDE).tir == 1 &&
                              dr_fresnel_unpolarized(n, hi, DR_FROM_INSIDE).tir == 0,
                          "n=%.17g: no TIR at cos %.17g or TIR at %.17g", n, lo, hi))
                continue;
            double c = impl_critical(n, lo, hi);
            dr_fresnel f = dr_fresnel_unpolarized(n, c, DR_FROM_INSIDE);
            ref_fresnel ref = ref_eval(n, c, 1, 1);
            double delta = delta_ct2(n, 1);
            double bct = bound_ct((double)ref.cos_t, delta);
            double d0 = (double)ref_dr_dct(n, 1, c, 0);
            double jump = 1 - f.r;
            double limit = (double)(1 - ref.r) + 8 * eps + 1.5 * d0 * bct;
            printf("n=%-12.10g critical cos %.17g, impl boundary at %.17g (%+.3g rel): "
                   "jump 1-r = %.3g (ref 1-r there %.3g, limit %.3g)\n",
                   n, cc, c, (c - cc) / cc, jump, (double)(1 - ref.r), limit);
            if (jump / limit > worst_ratio)
                worst_ratio = jump / limit;
            if (jump > worst_jump)
                worst_jump = jump;
            /* And r climbs to 1 as cos_i → cos_c from the transmitting side,
             * probed with relative steps 10^-j down to 100× the rounding band
             * of cos_i (δ / (2 η² cos_c²)), inside which r is noise. */
            double prev = -1;
            int monotone = 1, probes = 0;
            double band_rel = delta / (2 * n * n * cc * cc);
            for (int j = 1; pow(10.0, -j) >= 100 * band_rel; j++) {
                double cj = cc * (1 + pow(10.0, -j));
                if (cj > 1.0)
                    continue;
                probes++;
                double rj = dr_fresnel_unpolarized(n, cj, DR_FROM_INSIDE).r;
                if (rj < prev)
                    monotone = 0;
                prev = rj;
            }
            th_check(monotone && probes >= 2,
                     "n=%.17g: r not increasing toward the critical angle (%d probes)", n,
                     probes);
        }
        printf("largest jump 1 - r at the critical angle: %.3g\n", worst_jump);
        th_measure_le("critical angle: max jump / limit", worst_ratio, 1.0);
    }

    /* n → 1: r → 0 for fixed cos_i (from outside and inside). The first-order
     * expansion gives r ≈ ((n−1)/(2 cos_i²))²; check r ≤ ((n−1)/cos_i²)² + 8 eps
     * and that r shrinks monotonically with n − 1. */
    {
        double worst = 0;
        static const double cosines[] = {0.2, 0.5, 0.9, 1.0};
        for (size_t i = 0; i < sizeof cosines / sizeof cosines[0]; i++) {
            for (int side = 0; side < 2; side++) {
                double prev = 2;
                for (int k = 1; k <= 15; k++) {
                    double dn = pow(10.0, -k);
                    double n = 1 + dn;
                    double ci = cosines[i];
                    double r = dr_fresnel_unpolarized(n, ci,
                                                      side ? DR_FROM_INSIDE : DR_FROM_OUTSIDE).r;
                    double lim = (dn / (ci * ci)) * (dn / (ci * ci)) + 8 * eps;
                    if (r / lim > worst)
                        worst = r / lim;
                    th_check(r <= prev + 4 * eps, "n -> 1: r grew at n=%.17g cos_i=%g", n, ci);
                    prev = r;
                }
                double r1 = dr_fresnel_unpolarized(1.0, cosines[i],
                                                   side ? DR_FROM_INSIDE : DR_FROM_OUTSIDE).r;
                if (r1 / (8 * eps) > worst)
                    worst = r1 / (8 * eps);
            }
        }
        th_measure_le("n -> 1: max r / ((n-1)^2/cos_i^4 + 8 eps)", worst, 1.0);
    }
    return th_finish("test_fresnel");
}
