/* test_connection_far.c — the far field of the connections (docs/model.md
 * §13) against closed forms and a ray count:
 *
 *  1. the limit: dr_connect_external at the point d·w, d = 10³ … 10⁸,
 *     against dr_connect_direction along w: (density × d²) / F − 1 must
 *     follow c1 / d, c1 the first-order term derived in model.md §13
 *     ("Far-field limit") from the traced rays' α' and α'' (long double
 *     finite differences), to a remainder O(1/d²);
 *  2. energy: the power every order scatters into the sphere of
 *     directions, 2π ∫ Σ w F sin Θ dΘ over dr_connect_direction's paths,
 *     equals the power its rays carry, 2π ∫ w_k(φ) sin φ cos φ dφ (long
 *     double Fresnel of its own); summed over the orders −1 … 7 plus the
 *     tail of the higher ones it is π r² (χ = 0: a lossless sphere
 *     scatters what it intercepts) or the closed form of the absorbing
 *     sphere (χ > 0);
 *  3. a ray count: parallel rays stratified over the disk's area, traced
 *     by vector Snell's law and binned by their exit angle, against the
 *     integral of F over each bin, with the count's bound derived from the
 *     stratification.
 */
#include <float.h>
#include <math.h>
#include <stdio.h>

#include "dropref/dr_optics.h"
#include "harness.h"
#include "sphere_trace_ref.h"

#define PI_L 3.1415926535897932384626433832795029L
#define HALF_PI_L 1.5707963267948966192313216916397514L
static const double pi = 3.14159265358979323846;

static dr_vec3 v3m(double x, double y, double z)
{
    dr_vec3 r = {x, y, z};
    return r;
}

/* The light along z; directions in the xz plane at polar angle Θ from it. */
static const dr_vec3 light = {0.0, 0.0, 1.0};
static dr_vec3 at_angle(double theta) { return v3m(sin(theta), 0.0, cos(theta)); }

/* The traced deviation α(φ) (atan2 of the exit direction, unwrapped near
 * φ0) and its first two derivatives by central differences. */
static ld traced_alpha(ld n, int k, ld phi)
{
    lv e, o;
    ref_trace(n, k, phi, &e, &o);
    return atan2l(o.y, o.x);
}

static ld wrap(ld a) { return a - 2 * PI_L * floorl(a / (2 * PI_L) + 0.5L); }

static void traced_slopes(ld n, int k, ld phi, ld *a1, ld *a2)
{
    ld h = 1e-5L, a0 = traced_alpha(n, k, phi);
    ld ap = wrap(traced_alpha(n, k, phi + h) - a0), am = wrap(traced_alpha(n, k, phi - h) - a0);
    ld ap2 = wrap(traced_alpha(n, k, phi + 2 * h) - a0), am2 = wrap(traced_alpha(n, k, phi - 2 * h) - a0);
    *a1 = (8 * (ap - am) - (ap2 - am2)) / (12 * h);
    *a2 = (16 * (ap + am) - (ap2 + am2)) / (12 * h * h);
}

/* 1. density × d² → F at the rate c1 / d. */
static void test_limit(void)
{
    typedef struct lcase {
        double n;
        int k;
        double theta_deg;
    } lcase;
    static const lcase cases[] = {
        {1.33, -1, 60}, {1.33, 0, 20}, {1.33, 1, 150}, {1.5, 2, 120},
        {2.5, 0, 40},   {1.33, 4, 80}, {4.0, 1, 100},  {1.0001, 3, 170},
    };
    static const double ds[6] = {1e3, 1e4, 1e5, 1e6, 1e7, 1e8};
    int compared = 0;
    double worst = 0;
    printf("far-field limit: (J d^2 / F - 1) against c1 / d\n");
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        const lcase *lc = &cases[c];
        double theta = lc->theta_deg * pi / 180;
        dr_vec3 w = at_angle(theta);
        dr_connection_result far = dr_connect_direction(lc->n, light, w, lc->k);
        for (int j = 0; j < far.count; j++) {
            const dr_sphere_path *fp = &far.paths[j];
            ld a1, a2;
            traced_slopes(lc->n, lc->k, fp->phi, &a1, &a2);
            if (fabsl(a1) < 0.05L || fabs(fp->phi) > 1.5 || fabs(fp->phi) < 0.02)
                continue; /* the rate holds away from folds, grazing and the axis */
            ld s = sinl(fp->phi), co = cosl(fp->phi);
            /* model.md §13: c1 = −(2 cos φ − sin² φ / cos φ) / α' + sin φ α'' / α'². */
            double c1 = (double)(-(2 * co - s * s / co) / a1 + s * a2 / (a1 * a1));
            printf("  n=%.4f k=%d Theta=%.0f deg phi=%+.6f F=%.6g c1=%+.5f:", lc->n, lc->k,
                   lc->theta_deg, fp->phi, fp->jacobian, c1);
            for (int i = 0; i < 6; i++) {
                double d = ds[i];
                dr_connection_result near =
                    dr_connect_external(lc->n, light, v3m(d * w.x, d * w.y, d * w.z), lc->k);
                int best = -1;
                for (int q = 0; q < near.count; q++)
                    if (best < 0 || fabs(near.paths[q].phi - fp->phi) < fabs(near.paths[best].phi - fp->phi))
                        best = q;
                th_check(best >= 0 && fabs(near.paths[best].phi - fp->phi) < 10.0 / d,
                         "limit case %zu path %d: no path of the point at d = %g near phi %g", c, j,
                         d, fp->phi);
                if (best < 0)
                    continue;
                double rel = near.paths[best].jacobian * d * d / fp->jacobian - 1;
                double remainder = fabs(rel - c1 / d);
                /* The remainder is second order, O((1 + c1²)/d²), above the
                 * rounding of the two densities (ε / |α'| each, relative). */
                double bound = 10 * (1 + c1 * c1) / (d * d) + 1e-13 / (double)fabsl(a1);
                printf(" %.2e", rel);
                worst = fmax(worst, remainder / bound);
                compared++;
            }
            printf("\n");
        }
    }
    th_check(compared >= 60, "far-field limit: only %d comparisons", compared);
    th_measure_le("far-field limit: worst |rel - c1/d| / bound", worst, 1);
}

/* Fresnel reflectances in long double (their own code). */
static void ld_fresnel(ld n, ld ci, ld *rs, ld *rp)
{
    ld st2 = (1 - ci * ci) / (n * n), ct = sqrtl(1 - st2);
    ld a = (ci - n * ct) / (ci + n * ct), b = (n * ci - ct) / (n * ci + ct);
    *rs = a * a;
    *rp = b * b;
}

/* Gauss–Legendre nodes and weights on [0, 1]. */
enum { GL = 24 };
static ld gl_x[GL], gl_w[GL];
static void gl_init(void)
{
    for (int i = 0; i < GL; i++) {
        ld x = cosl(PI_L * (i + 0.75L) / (GL + 0.5L)), dp = 0;
        for (int it = 0; it < 100; it++) {
            ld p0 = 1, p1 = x;
            for (int j = 2; j <= GL; j++) {
                ld p2 = ((2 * j - 1) * x * p1 - (j - 1) * p0) / j;
                p0 = p1;
                p1 = p2;
            }
            dp = GL * (x * p1 - p0) / (x * x - 1);
            ld dx = p1 / dp;
            x -= dx;
            if (fabsl(dx) < 1e-19L)
                break;
        }
        gl_x[i] = (1 - x) / 2;
        gl_w[i] = 1 / ((1 - x * x) * dp * dp);
    }
}

/* The far-field integrand of order k at Θ: Σ w Beer F sin Θ over the paths
 * (chi < 0: Σ F sin Θ, the geometry alone). */
static double far_integrand(double n, int k, double chi, double theta)
{
    dr_connection_result r = dr_connect_direction(n, light, at_angle(theta), k);
    double sum = 0;
    for (int j = 0; j < r.count; j++)
        sum += (chi < 0 ? 1.0 : r.paths[j].w * exp(-chi * r.paths[j].length)) *
               r.paths[j].jacobian;
    return sum * sin(theta);
}

/* ∫ over [a, b] with Θ = a + (b − a)(3t² − 2t³): the substitution makes a
 * 1/sqrt singularity at either end (a rainbow) smooth in t. */
static double integrate_piece(double n, int k, double chi, double a, double b, int panels)
{
    double sum = 0;
    for (int p = 0; p < panels; p++)
        for (int i = 0; i < GL; i++) {
            double t = (double)((p + gl_x[i]) / panels);
            double theta = a + (b - a) * t * t * (3 - 2 * t);
            double jac = (b - a) * 6 * t * (1 - t);
            sum += (double)gl_w[i] / panels * jac * far_integrand(n, k, chi, theta);
        }
    return sum;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* The angles in (0, π) where order k's branch count changes: the exit angle
 * at grazing entry and at the rainbow (both from the traced rays), folded
 * into [0, π]. */
static int breakpoints(double n, int k, double *cut)
{
    int count = 0;
    cut[count++] = 0;
    cut[count++] = pi;
    ld ag = traced_alpha(n, k, HALF_PI_L);
    cut[count++] = (double)fabsl(wrap(ag));
    /* The rainbow: the sign change of α' on (0, π/2). */
    ld prev = 0;
    for (int i = 1; i < 2000; i++) {
        ld phi = HALF_PI_L * i / 2000, a1, a2;
        traced_slopes(n, k, phi, &a1, &a2);
        if (i > 1 && (a1 < 0) != (prev < 0)) {
            ld lo = HALF_PI_L * (i - 1) / 2000, hi = phi, slo = prev;
            for (int it = 0; it < 70; it++) {
                ld m = 0.5L * (lo + hi), s1, s2;
                traced_slopes(n, k, m, &s1, &s2);
                if ((s1 < 0) == (slo < 0))
                    lo = m, slo = s1;
                else
                    hi = m;
            }
            cut[count++] = (double)fabsl(wrap(traced_alpha(n, k, 0.5L * (lo + hi))));
            break;
        }
        prev = a1;
    }
    qsort(cut, (size_t)count, sizeof cut[0], cmp_double);
    return count;
}

/* ∫_{S²} I_k dΩ / (E r²) from the directional connection. */
static double far_power(double n, int k, double chi)
{
    double cut[4];
    int cuts = breakpoints(n, k, cut);
    double sum = 0;
    for (int i = 0; i + 1 < cuts; i++)
        if (cut[i + 1] > cut[i])
            sum += integrate_piece(n, k, chi, cut[i], cut[i + 1], 16);
    return 2 * pi * sum;
}

/* 2π ∫_0^{π/2} f(φ) sin φ cos φ dφ for the per-ray weight of order k
 * (k ≥ 9: the tail Σ_{j ≥ 8} of the orders above 7), unpolarised. */
static ld ray_power(ld n, int k, ld chi)
{
    enum { PANELS = 64 };
    ld sum = 0;
    for (int p = 0; p < PANELS; p++)
        for (int i = 0; i < GL; i++) {
            ld phi = HALF_PI_L * (p + gl_x[i]) / PANELS, rs, rp;
            ld_fresnel(n, cosl(phi), &rs, &rp);
            ld R = (rs + rp) / 2, T = 1 - R;
            ld cb = sqrtl(1 - sinl(phi) * sinl(phi) / (n * n)), tau = expl(-chi * 2 * cb);
            ld f;
            if (k < 0)
                f = R;
            else if (k <= 7)
                f = T * T * powl(R, k) * powl(tau, k + 1);
            else
                f = T * T * powl(R, 8) * powl(tau, 9) / (1 - R * tau);
            sum += gl_w[i] / PANELS * HALF_PI_L * f * sinl(phi) * cosl(phi);
        }
    return 2 * PI_L * sum;
}

/* The absorbing sphere's scattered power (model.md §13 "uniform
 * environment" form, per ray): 2π ∫ [R + T² τ / (1 − R τ)] sin φ cos φ dφ. */
static ld closed_form_power(ld n, ld chi)
{
    enum { PANELS = 64 };
    ld sum = 0;
    for (int p = 0; p < PANELS; p++)
        for (int i = 0; i < GL; i++) {
            ld phi = HALF_PI_L * (p + gl_x[i]) / PANELS, rs, rp;
            ld_fresnel(n, cosl(phi), &rs, &rp);
            ld R = (rs + rp) / 2, T = 1 - R;
            ld cb = sqrtl(1 - sinl(phi) * sinl(phi) / (n * n)), tau = expl(-chi * 2 * cb);
            sum += gl_w[i] / PANELS * HALF_PI_L * (R + T * T * tau / (1 - R * tau)) * sinl(phi) *
                   cosl(phi);
        }
    return 2 * PI_L * sum;
}

static void test_energy(void)
{
    static const double ns[4] = {1.0001, 1.33, 1.5, 2.5};
    static const double chis[2] = {0.0, 0.1};
    double worst_order = 0, worst_total = 0;
    for (int c = 0; c < 2; c++)
        for (int in = 0; in < 4; in++) {
            double n = ns[in], chi = chis[c];
            double total = 0;
            printf("energy n=%.4f chi r=%.2f: per order (far field - rays) / pi:", n, chi);
            for (int k = -1; k <= 7; k++) {
                double far = far_power(n, k, chi);
                ld rays = ray_power(n, k, chi);
                double rel = (double)((far - rays) / PI_L);
                printf(" %.1e", rel);
                worst_order = fmax(worst_order, fabs(rel));
                total += far;
            }
            ld tail = ray_power(n, 9, chi);
            ld want = chi == 0 ? PI_L : closed_form_power(n, chi);
            double residual = (double)((total + tail - want) / PI_L);
            printf("\n  sum over orders -1..7 = %.15f pi, tail (orders >= 8) = %.3e pi, "
                   "%s = %.15f pi: residual %.2e\n",
                   total / pi, (double)(tail / PI_L), chi == 0 ? "intercepted" : "closed form",
                   (double)(want / PI_L), residual);
            worst_total = fmax(worst_total, fabs(residual));
        }
    /* The densities round to ~1e-13 relative (the rainbow ends carry
     * vanishing weight); the quadratures are converged far below. */
    /* The densities round to ~1e-13 relative (the rainbow ends carry
     * vanishing weight); the quadratures are converged far below. */
    th_measure_le("energy: worst per-order |far field - rays| / (pi r^2)", worst_order, 1e-11);
    th_measure_le("energy: worst |sum + tail - intercepted| / (pi r^2)", worst_total, 1e-11);
}

/* 3. Stratified rays over the disk's area (u = b² uniform), binned by exit
 * angle, against ∫_bin F 2π sin Θ dΘ. The bin's preimage in u is at most one
 * interval per monotonic piece of Θ(u): α has at most two on (0, π/2)
 * (split at the rainbow), of total variation ≤ ∫ |α'| ≤ (k + 2)π, and
 * folding α into Θ ∈ [0, π] splits them where α crosses a multiple of π:
 * at most k + 6 pieces. The midpoint rule counts an interval to ±1 ray, so
 * |count π/N − ∫| ≤ (k + 6) π / N. */
static void test_ray_count(void)
{
    enum { RAYS = 200000, BINS = 60 };
    static const double ns[2] = {1.33, 2.5};
    static long hist[BINS];
    double worst = 0;
    long rays_binned = 0;
    for (int in = 0; in < 2; in++)
        for (int k = -1; k <= 7; k++) {
            double n = ns[in];
            for (int b = 0; b < BINS; b++)
                hist[b] = 0;
            for (int i = 0; i < RAYS; i++) {
                ld u = (i + 0.5L) / RAYS, phi = asinl(sqrtl(u));
                lv e, o;
                if (!ref_trace(n, k, phi, &e, &o))
                    continue;
                ld theta = acosl(fmaxl(-1, fminl(1, o.x)));
                int bin = (int)(theta / PI_L * BINS);
                hist[bin < BINS ? bin : BINS - 1]++;
                rays_binned++;
            }
            double cut[4];
            int cuts = breakpoints(n, k, cut);
            double worst_case = 0, bound = (k + 6) * pi / RAYS;
            for (int b = 0; b < BINS; b++) {
                double lo = pi * b / BINS, hi = pi * (b + 1) / BINS;
                double edges[6];
                int ne = 0;
                edges[ne++] = lo;
                for (int q = 0; q < cuts; q++)
                    if (cut[q] > lo && cut[q] < hi)
                        edges[ne++] = cut[q];
                edges[ne++] = hi;
                double want = 0;
                for (int q = 0; q + 1 < ne; q++)
                    want += 2 * pi * integrate_piece(n, k, -1.0, edges[q], edges[q + 1], 2);
                double got = hist[b] * pi / RAYS;
                worst_case = fmax(worst_case, fabs(got - want));
            }
            printf("ray count n=%.2f k=%d: worst bin |count pi/N - integral of F| = %.3e "
                   "(bound %.3e)\n",
                   n, k, worst_case, bound);
            worst = fmax(worst, worst_case / bound);
        }
    th_check(rays_binned == 18L * RAYS, "ray count: %ld rays binned", rays_binned);
    th_measure_le("ray count: worst bin error / its bound", worst, 1);
}

int main(void)
{
#if LDBL_MANT_DIG < 64
    printf("long double has %d mantissa bits: no extended reference, SKIP\n", LDBL_MANT_DIG);
    return 77;
#else
    gl_init();
    test_limit();
    test_energy();
    test_ray_count();
    return th_finish("optics_connection_far");
#endif
}
