/* entry.c — model.md §6: where does refracted directional light enter the
 * sphere to reach a given point? All paths, both signs of cos ξ.
 *
 * The unknown is t = sin β. Two forms of the same condition are used:
 *   the entry quartic f(t) (eq. 1, the paper's form, cheap: Newton runs on it),
 *   the entry residual g(t) = sin(2β − φ) − c (unsquared: no spurious roots).
 * f = −g · (A + B) with A = 2t cos β cos φ ≥ 0 and B = c + n t (1 − 2t²), and
 * A + B = 2A ≥ 0 at every root of g, so f and g share the roots that matter.
 * g is monotonic on each side of the turning point of the deviation ξ(φ), so
 * each monotonic sub-interval holds at most one root of g: a sign change of g
 * over it is both the existence test and the bracket that safeguards Newton.
 */
#include <float.h>
#include <math.h>

#include "dropref/dr_optics.h"
#include "vec3.h"

static const double half_pi = 1.5707963267948966192313216916398;

double dr_entry_quartic(double n, double c, double t)
{
    double nc = n * c;
    return (((4.0 * t - 4.0 * nc) * t + (n * n - 4.0)) * t + 2.0 * nc) * t + c * c;
}

static double entry_quartic_slope(double n, double c, double t)
{
    double nc = n * c;
    return ((16.0 * t - 12.0 * nc) * t + 2.0 * (n * n - 4.0)) * t + 2.0 * nc;
}

double dr_entry_residual(double n, double c, double t)
{
    double cos_beta = sqrt_one_minus_sq(t);
    double cos_phi = sqrt_one_minus_sq(n * t);
    /* sin(2β − φ) = 2 sin β cos β cos φ − (1 − 2 sin² β) sin φ */
    return 2.0 * t * cos_beta * cos_phi - n * t * (1.0 - 2.0 * t * t) - c;
}

/* dg/dt; infinite at grazing entry (cos φ = 0), where the bracket takes over. */
static double entry_residual_slope(double n, double t)
{
    double cos_beta = sqrt_one_minus_sq(t);
    double cos_phi = sqrt_one_minus_sq(n * t);
    if (cos_beta == 0.0 || cos_phi == 0.0)
        return INFINITY;
    return 2.0 * cos_beta * cos_phi - 2.0 * t * t * cos_phi / cos_beta
           - 2.0 * n * n * t * t * cos_beta / cos_phi - n + 6.0 * n * t * t;
}

double dr_entry_deviation(double n, double phi)
{
    return half_pi + phi - 2.0 * asin(sin(phi) / n);
}

double dr_entry_turning_t(double n)
{
    if (n >= 2.0)
        return 0.0;
    if (n <= 1.0)
        return 1.0 / n;
    /* cos² φ₁ = (n² − 1)/3  ⇔  sin² φ₁ = (4 − n²)/3, and t₁ = sin φ₁ / n. */
    return sqrt((4.0 - n * n) / 3.0) / n;
}

/* A bracket [a, b] of g with g(a), g(b) of opposite signs. */
typedef struct bracket {
    double a, ga, b, gb;
} bracket;

static void bracket_shrink(bracket *br, double t, double gt)
{
    if ((gt < 0.0) == (br->ga < 0.0)) {
        br->a = t;
        br->ga = gt;
    } else {
        br->b = t;
        br->gb = gt;
    }
}

static int bracket_collapsed(const bracket *br)
{
    double scale = fmax(fabs(br->a), fabs(br->b));
    return fabs(br->b - br->a) <= 4.0 * DBL_EPSILON * scale || br->b == br->a;
}

/* Refines the root of g in *br. iterations ≥ 0: that many Newton steps on
 * the quartic f (the paper's iteration); DR_ENTRY_EXACT: Newton on g until
 * it converges. Either way a step that leaves the bracket is replaced by the
 * bracket's secant point or its midpoint, alternately. Returns t; *spent and *residual report the work and g(t). */
static double refine_root(double n, double c, bracket br, int iterations,
                          int *spent, double *residual)
{
    int exact = iterations == DR_ENTRY_EXACT;
    int limit = exact ? 200 : iterations;
    /* Initial guess: the secant (regula falsi) point of the bracket. */
    double t = br.a + (br.b - br.a) * (br.ga / (br.ga - br.gb));
    if (!(t > br.a && t < br.b))
        t = 0.5 * (br.a + br.b);
    double gt = dr_entry_residual(n, c, t);
    bracket_shrink(&br, t, gt);
    int k = 0, fallbacks = 0;
    while (k < limit && gt != 0.0) {
        if (exact && bracket_collapsed(&br))
            break;
        double step = exact ? gt / entry_residual_slope(n, t)
                            : dr_entry_quartic(n, c, t) / entry_quartic_slope(n, c, t);
        /* A Newton step of a few ulp: converged to the precision of g. */
        if (exact && fabs(step) <= 2.0 * DBL_EPSILON * fabs(t))
            break;
        double next = t - step;
        if (!(next > br.a && next < br.b)) {
            /* Outside the bracket: fall back to its secant point, or to
             * bisection every other time so a stuck end cannot stall it. */
            next = (++fallbacks & 1) ? br.a + (br.b - br.a) * (br.ga / (br.ga - br.gb))
                                     : 0.5 * (br.a + br.b);
            if (!(next > br.a && next < br.b))
                next = 0.5 * (br.a + br.b);
        }
        k++;
        if (next == t)
            break;
        t = next;
        gt = dr_entry_residual(n, c, t);
        bracket_shrink(&br, t, gt);
    }
    if (exact) {
        /* Return the best of the final iterate and the bracket ends. */
        if (fabs(br.ga) < fabs(gt)) {
            t = br.a;
            gt = br.ga;
        }
        if (fabs(br.gb) < fabs(gt)) {
            t = br.b;
            gt = br.gb;
        }
    }
    *spent = k;
    *residual = gt;
    return t;
}

/* Builds the path for root t on `side` in the plane of L and X. */
static dr_entry_path make_path(double n, dr_vec3 light, dr_vec3 x_axis, int side,
                               double t, int spent, double residual)
{
    dr_entry_path p;
    double sin_phi = n * t;
    if (sin_phi > 1.0)
        sin_phi = 1.0; /* defensive: the bracket keeps t ≤ 1/n */
    double cos_phi = sqrt_one_minus_sq(sin_phi);
    p.t = t;
    p.phi = asin(sin_phi);
    p.beta = asin(t);
    /* a = −cos φ L ± sin φ X: incidence angle φ, on the requested side. */
    p.entry_normal = v3_combine(light, -cos_phi, x_axis, side * sin_phi);
    /* Inside direction: Snell at a with η = 1/n. */
    double cos_beta = sqrt_one_minus_sq(t);
    p.chord_dir = snell_direction(light, p.entry_normal, 1.0 / n, cos_phi, cos_beta);
    p.length = 2.0 * cos_beta;
    p.transmission = dr_fresnel_unpolarized(n, cos_phi, DR_FROM_OUTSIDE).t;
    p.side = side;
    p.iterations = spent;
    p.residual = residual;
    return p;
}

static int same_path(const dr_entry_path *p, const dr_entry_path *q)
{
    dr_vec3 d = v3_sub(p->entry_normal, q->entry_normal);
    return v3_dot(d, d) <= 1e-24; /* |Δa| ≤ 1e-12 */
}

static void add_path(dr_entry_result *r, dr_entry_path p)
{
    for (int i = 0; i < r->count; i++)
        if (same_path(&r->paths[i], &p))
            return;
    if (r->count == DR_ENTRY_MAX_PATHS)
        return; /* defensive: geometry allows at most three */
    /* Insertion keeps the paths sorted by t, then by side. */
    int i = r->count++;
    while (i > 0 && (r->paths[i - 1].t > p.t ||
                     (r->paths[i - 1].t == p.t && r->paths[i - 1].side < p.side))) {
        r->paths[i] = r->paths[i - 1];
        i--;
    }
    r->paths[i] = p;
}

dr_entry_result dr_entry_solve(double n, dr_vec3 light, dr_vec3 normal, int iterations)
{
    dr_entry_result r;
    r.count = 0;
    double sin_xi = v3_dot(light, normal);
    if (sin_xi < 0.0) {
        r.lit = DR_LIT_DIRECT;
        return r;
    }
    /* cos ξ = |L × m| (accurate near the antipode, where 1 − sin² ξ is not);
     * X = the unit component of m perpendicular to L, = (L × m) × L / cos ξ. */
    dr_vec3 lxm = v3_cross(light, normal);
    double cos_xi = v3_length(lxm);
    dr_vec3 x_axis, unused;
    if (cos_xi > 1e-150) {
        x_axis = v3_normalize(v3_cross(lxm, light));
    } else {
        /* m = L: every plane through L is a plane of incidence; model.md fixes
         * X as the first axis of the hemisphere frame of L. */
        cos_xi = 0.0;
        dr_hemisphere_frame(light, &x_axis, &unused);
    }

    /* Monotonic sub-intervals of t ∈ [0, 1/n], split at the turning point. */
    double t_max = 1.0 / n;
    double t_turn = dr_entry_turning_t(n);
    double ends[3] = {0.0, t_turn, t_max};
    int pieces = (t_turn > 0.0 && t_turn < t_max) ? 2 : 1;
    if (pieces == 1)
        ends[1] = t_max;

    for (int side = 1; side >= -1; side -= 2) {
        double c = side * cos_xi;
        for (int k = 0; k < pieces; k++) {
            bracket br = {ends[k], dr_entry_residual(n, c, ends[k]),
                          ends[k + 1], dr_entry_residual(n, c, ends[k + 1])};
            double t, residual;
            int spent = 0;
            if (br.ga == 0.0) {
                t = br.a;
                residual = 0.0;
            } else if (br.gb == 0.0) {
                t = br.b;
                residual = 0.0;
            } else if ((br.ga < 0.0) != (br.gb < 0.0)) {
                t = refine_root(n, c, br, iterations, &spent, &residual);
            } else {
                continue; /* no sign change: no path on this piece */
            }
            add_path(&r, make_path(n, light, x_axis, side, t, spent, residual));
        }
    }
    r.lit = r.count > 0 ? DR_LIT_REFRACTED : DR_LIT_NONE;
    return r;
}
