/* connection_branches.c — docs/model.md §13 "Analytic brackets": the roots
 * of the connection angle G(φ) ≡ ψ (mod 2π), bracketed from closed forms.
 *
 * In the plane frame the miss of the exit line is h(φ) = d sin(ψ − α) −
 * sin φ (the exit line keeps the entry's impact parameter sin φ), and its
 * roots with the point ahead of the exit point are exactly the solutions of
 * α(φ) + β_d(φ) ≡ ψ, β_d = asin(sin φ / d): the point acts as one more
 * refraction, of index d. With p = k + 1 chords
 *
 *     G(φ)  = −kπ − 2φ + 2p β_n(φ) + β_d(φ),
 *     G'(φ) = −2 + 2p β_n'(φ) + β_d'(φ),   β_x' = cos φ / sqrt(x² − sin² φ).
 *
 * β_x' is even, positive and strictly decreasing on [0, π/2] for x > 1 (its
 * square is (1 − s²)/(x² − s²), s = sin φ), so G' is even and decreasing on
 * [0, π/2]: it has at most one zero φ* there, and G is monotonic on
 * [−π/2, −φ*], [−φ*, φ*], [φ*, π/2]. φ* lies between the rainbow angle
 * (α' = 0, cos² φ = (n² − 1)/(p² − 1); 0 when there is none) and the angle
 * where α' = −β_d'(lo), both closed forms. On a monotonic piece every
 * multiple of 2π between the values at its ends is one root: no root is
 * missed and none is counted twice, whatever the point.
 */
#include <float.h>
#include <math.h>

#include "connection_internal.h"
#include "root_solve.h"
#include "vec3.h"

static const double pi = 3.14159265358979323846264338327950288;
static const double half_pi = 1.57079632679489661923132169163975144;
static const double two_pi = 6.28318530717958647692528676655900577;

/* f(x) and f'(x) of a function solve() finds a root of. */
typedef double (*solve_fn)(const void *ctx, double x, double *slope);

typedef struct solve_call {
    solve_fn f;
    const void *ctx;
} solve_call;

static double solve_eval(void *user, double x, double *slope)
{
    const solve_call *c = user;
    return c->f(c->ctx, x, slope);
}

/* The root of f in [a, b], f(a) and f(b) nonzero and of opposite signs: the
 * one bracketed safeguarded Newton iteration (root_solve.h, the entry
 * solve's), to a step of 2 ulp of 1 (scale 1: x is an angle in
 * [−π/2, π/2], and a relative test would never end at x ≈ 0). */
static double solve(double a, double b, double fa, double fb, solve_fn f, const void *ctx)
{
    solve_call c = {f, ctx};
    return drk_root_solve(solve_eval, &c, a, fa, b, fb, 200, 1, 1.0).t;
}

/* β_x(φ) = asin(sin φ / x) with its first and second derivatives, x ≥ 1
 * (x = 1: β = φ). */
typedef struct bend {
    double angle, slope, curve;
} bend;

static bend bend_of(double x, double phi, double s, double c)
{
    bend r;
    if (x == 1.0) {
        r.angle = phi;
        r.slope = 1.0;
        r.curve = 0.0;
        return r;
    }
    double w = sqrt((x - s) * (x + s)); /* x cos β */
    r.angle = asin(s / x);
    r.slope = c / w;
    r.curve = -s * ((x - 1.0) * (x + 1.0)) / (w * w * w);
    return r;
}

static int far_field(const branch_map *m) { return !(m->d < HUGE_VAL); }

/* G, G' and G'' at φ. */
static double angle_terms(const branch_map *m, double phi, double *g1, double *g2)
{
    int p = m->order + 1;
    double s = sin(phi), c = cos(phi);
    double g = -m->order * pi - 2.0 * phi, d1 = -2.0, d2 = 0.0;
    if (p > 0) {
        bend bn = bend_of(m->n, phi, s, c);
        g += 2.0 * p * bn.angle;
        d1 += 2.0 * p * bn.slope;
        d2 += 2.0 * p * bn.curve;
    }
    if (!far_field(m)) {
        bend bd = bend_of(m->d, phi, s, c);
        g += bd.angle;
        d1 += bd.slope;
        d2 += bd.curve;
    }
    if (g1)
        *g1 = d1;
    if (g2)
        *g2 = d2;
    return g;
}

double branch_angle(const branch_map *m, double phi, double *slope)
{
    return angle_terms(m, phi, slope, NULL);
}

/* G' and G'' (for the solve of G' = 0). */
static double angle_slope(const void *ctx, double phi, double *curve)
{
    double g1;
    (void)angle_terms(ctx, phi, &g1, curve);
    return g1;
}

/* The φ ∈ [0, π/2] where β_n'(φ) = t, for 0 < t < 1 (β_n' falls from 1/n
 * at 0 to 0 at π/2; t ≥ 1/n gives 0): cos² φ = t² (n² − 1) / (1 − t²). */
static double where_bend_slope(double n, double t)
{
    double cos2 = t * t * ((n - 1.0) * (n + 1.0)) / ((1.0 - t) * (1.0 + t));
    return acos(sqrt(fmin(1.0, fmax(0.0, cos2))));
}

/* The breakpoints: {−π/2, π/2}, or {−π/2, −φ*, φ*, π/2} when G' changes
 * sign on (0, π/2). */
static int branch_cuts(const branch_map *m, double cut[4])
{
    int p = m->order + 1;
    double unused;
    double g0 = angle_slope(m, 0.0, &unused);
    /* G'(π/2) = −2 + 2p β_n'(π/2) (β_d'(π/2) = 0 as d > 1): β_n'(π/2) is 0
     * for n > 1, 1 for n = 1. */
    double g_end = -2.0 + (m->n == 1.0 ? 2.0 * p : 0.0);
    cut[0] = -half_pi;
    if (!(g0 > 0.0 && g_end < 0.0)) {
        cut[1] = half_pi;
        return 2;
    }
    /* Rainbow angle: α'(φ) = 0 where p β_n' = 1; it exists when n < p. */
    double lo = m->n < p ? where_bend_slope(m->n, 1.0 / p) : 0.0;
    double star = lo;
    if (!far_field(m)) {
        /* G' ≥ α' puts φ* at or beyond lo; beyond lo, β_d' ≤ β_d'(lo) = c,
         * so G' ≤ α' + c, and G' < 0 once α' < −c: at hi, p β_n' = 1 − c/2. */
        double c = bend_of(m->d, lo, sin(lo), cos(lo)).slope;
        double hi = where_bend_slope(m->n, (1.0 - 0.5 * c) / p);
        double flo, fhi;
        flo = angle_slope(m, lo, &unused);
        fhi = angle_slope(m, hi, &unused);
        if (!(flo > 0.0))
            star = lo;
        else if (!(fhi < 0.0))
            star = hi;
        else
            star = solve(lo, hi, flo, fhi, angle_slope, m);
    }
    cut[1] = -star;
    cut[2] = star;
    cut[3] = half_pi;
    return 4;
}

typedef struct target_ctx {
    const branch_map *m;
    double target;
} target_ctx;

static double angle_minus_target(const void *ctx, double phi, double *slope)
{
    const target_ctx *t = ctx;
    return branch_angle(t->m, phi, slope) - t->target;
}

int branch_roots(const branch_map *m, double psi, double *phi, double *residual, int max)
{
    double cut[4], value[4];
    int cuts = branch_cuts(m, cut);
    for (int i = 0; i < cuts; i++)
        value[i] = branch_angle(m, cut[i], NULL);
    int count = 0;
    for (int i = 0; i + 1 < cuts; i++) {
        double a = cut[i], b = cut[i + 1], ga = value[i], gb = value[i + 1];
        if (!(b > a))
            continue;
        double lo = fmin(ga, gb), hi = fmax(ga, gb);
        double m_lo = ceil((lo - psi) / two_pi), m_hi = floor((hi - psi) / two_pi);
        /* G is monotonic here: one root per multiple of 2π in [lo, hi],
         * taken in ascending φ. */
        int step = ga <= gb ? 1 : -1;
        double first = step > 0 ? m_lo : m_hi, last = step > 0 ? m_hi : m_lo;
        for (double k = first; step > 0 ? k <= last : k >= last; k += step) {
            target_ctx t = {m, psi + two_pi * k};
            double fa = ga - t.target, fb = gb - t.target, x;
            if (fa == 0.0)
                x = a;
            else if (fb == 0.0)
                x = b;
            else if ((fa < 0.0) != (fb < 0.0))
                x = solve(a, b, fa, fb, angle_minus_target, &t);
            else
                continue; /* the multiple lies within rounding of an end */
            /* A root at a shared breakpoint is found from both sides. */
            if (count > 0 && fabs(x - phi[count - 1]) <= 1e-13)
                continue;
            if (count == max)
                return count; /* defensive: more than the geometry gives */
            phi[count] = x;
            residual[count] = angle_minus_target(&t, x, NULL);
            count++;
        }
    }
    return count;
}
