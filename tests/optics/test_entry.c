/* test_entry.c — the entry-point solve (dr_entry_solve, model.md §5.3) against
 * a brute-force tracer that shares no code with the solver.
 *
 * The reference works in the plane of L and m (every refracted path that
 * reaches m lies in it: the ray inside stays in the plane of L, the entry
 * normal and the centre). There it walks the entry point over the whole lit
 * half-circle (both sides of the line of L), refracts L by vector Snell's law,
 * follows the chord to the second intersection with the unit circle and
 * measures the signed miss (the sine of the angle from the exit point to m).
 * The scan runs in long double on a fixed grid, refined geometrically toward
 * grazing entry and toward the axis; sign changes are bisected in long double
 * and polished in __float128; local extrema of the miss that come near zero
 * are searched for pairs of close roots (the caustic). Roots whose extremum
 * is shallower than the solver's precision can resolve, and roots at grazing
 * entry, are "ambiguous": the solver may or may not return them.
 *
 * Measured: paths missed and spurious (both must be 0), the largest error in
 * t = sin β and in the entry normal, the largest residual, the consistency of
 * each returned path (chord, length, angles, Fresnel T in __float128), the
 * worked figures of method.md §5.3, and the error after a fixed number of
 * Newton steps.
 */
#include <float.h>
#include <math.h>
#include "quad_ref.h"
#include <stdlib.h>
#include <string.h>

#include "dropref/dr_optics.h"
#include "harness.h"

__extension__ typedef __float128 qd;
typedef long double ld;

#define PI_L 3.141592653589793238462643383279502884L
#define DEG_L (PI_L / 180.0L)

/* Depth (in miss units, the sine of an angle) below which a tangency or a
 * pair of roots around an extremum counts as "at the caustic": a double
 * solve cannot tell whether the pair exists. */
#define CAUSTIC_EPS 1e-12L
/* cos φ below which a root counts as grazing entry: t is within ~1e-14 of
 * 1/n there and the solver may clamp it to the end of its interval. */
#define GRAZING_COS 1e-7L
/* A solver path matches a reference root when the entry normals are this
 * close (plus the root's own conditioning). */
#define MATCH_TOL 1e-6
/* A path near an ambiguous location (caustic, grazing end) is not spurious. */
#define AMBIGUOUS_RADIUS 1e-4

enum { GRID_MAX = 1400, MAX_ROOTS = 16, SWEEP_LEVELS = 8 };
static const int sweep_iterations[SWEEP_LEVELS] = {0, 1, 2, 3, 4, 6, 8,
                                                   DR_ENTRY_EXACT};

/* ------------------------------------------------------------------------ */
/* The 2-D tracer. Frame: L = (1, 0), X = (0, 1); entry normal a = (cos θ,   */
/* sin θ) with θ ∈ [π/2, 3π/2] so that L·a ≤ 0; m = (sin ξ, cos ξ) = (p, q). */
/* ------------------------------------------------------------------------ */

/* Exit point of the refracted ray entering at the unit normal (ax, ay). */
static void trace_ld(ld eta, ld ax, ld ay, ld *ex, ld *ey)
{
    ld cos_phi = -ax;
    ld cos_beta = sqrtl(1.0L - eta * eta * ay * ay);
    ld k = eta * cos_phi - cos_beta; /* d = eta L + k a */
    ld dx = eta + k * ax, dy = k * ay;
    *ex = ax + 2.0L * cos_beta * dx; /* chord length −2 a·d = 2 cos β */
    *ey = ay + 2.0L * cos_beta * dy;
}

static void trace_q(qd eta, qd ax, qd ay, qd *ex, qd *ey)
{
    qd cos_phi = -ax;
    qd cos_beta = sqrtq(1 - eta * eta * ay * ay);
    qd k = eta * cos_phi - cos_beta;
    qd dx = eta + k * ax, dy = k * ay;
    *ex = ax + 2 * cos_beta * dx;
    *ey = ay + 2 * cos_beta * dy;
}

/* Signed miss: sin of the angle from the exit point to m; *near = e·m. */
static ld miss_ld(ld eta, ld ax, ld ay, ld p, ld q, ld *near)
{
    ld ex, ey;
    trace_ld(eta, ax, ay, &ex, &ey);
    *near = ex * p + ey * q;
    return ex * q - ey * p;
}

static qd miss_q(qd eta, qd ax, qd ay, qd p, qd q)
{
    qd ex, ey;
    trace_q(eta, ax, ay, &ex, &ey);
    return ex * q - ey * p;
}

static ld miss_at(ld eta, ld theta, ld p, ld q)
{
    ld near;
    return miss_ld(eta, cosl(theta), sinl(theta), p, q, &near);
}

typedef struct scan_grid {
    int count;
    ld theta[GRID_MAX], ax[GRID_MAX], ay[GRID_MAX];
} scan_grid;

static int cmp_ld(const void *a, const void *b)
{
    ld x = *(const ld *)a, y = *(const ld *)b;
    return (x > y) - (x < y);
}

/* Uniform steps plus geometric refinement toward grazing (θ = π/2, 3π/2,
 * where features shrink like sqrt(n − 1)) and toward the axis (θ = π, where
 * the turning point sits for n → 2). */
static void grid_build(scan_grid *g)
{
    const int uniform = 1024;
    ld step = PI_L / uniform;
    int c = 0;
    for (int i = 0; i <= uniform; i++)
        g->theta[c++] = PI_L / 2 + step * i;
    for (int k = 1; k <= 60; k++) {
        ld h = step * ldexpl(1.0L, -k);
        g->theta[c++] = PI_L / 2 + h;
        g->theta[c++] = 3 * PI_L / 2 - h;
        if (k <= 40) {
            g->theta[c++] = PI_L - h;
            g->theta[c++] = PI_L + h;
        }
    }
    qsort(g->theta, (size_t)c, sizeof g->theta[0], cmp_ld);
    g->count = c;
    for (int i = 0; i < c; i++) {
        g->ax[i] = cosl(g->theta[i]);
        g->ay[i] = sinl(g->theta[i]);
    }
    /* The exact ends and the axis. */
    g->ax[0] = 0, g->ay[0] = 1;
    g->ax[c - 1] = 0, g->ay[c - 1] = -1;
    for (int i = 0; i < c; i++)
        if (g->theta[i] == PI_L)
            g->ax[i] = -1, g->ay[i] = 0;
}

/* Long-double bisection of a bracket with a sign change. */
static void bisect_ld(ld eta, ld p, ld q, ld *lo, ld *hi)
{
    ld glo = miss_at(eta, *lo, p, q);
    for (int i = 0; i < 90; i++) {
        ld mid = 0.5L * (*lo + *hi);
        if (mid <= *lo || mid >= *hi)
            break;
        ld gm = miss_at(eta, mid, p, q);
        if ((gm < 0) == (glo < 0))
            *lo = mid, glo = gm;
        else
            *hi = mid;
    }
}

/* Quad polish: a(τ) = normalize(a_lo + τ (a_hi − a_lo)); find a sign change
 * in τ (widening if the long-double bracket was off), then Illinois. */
static void polish_q(qd eta, ld th_lo, ld th_hi, qd p, qd q, qd *ax, qd *ay)
{
    qd x0 = cosq((qd)th_lo), y0 = sinq((qd)th_lo);
    qd x1 = cosq((qd)th_hi), y1 = sinq((qd)th_hi);
#define A_OF(tau, X, Y)                                                        \
    do {                                                                       \
        qd ux_ = x0 + (tau) * (x1 - x0), uy_ = y0 + (tau) * (y1 - y0);         \
        qd r_ = sqrtq(ux_ * ux_ + uy_ * uy_);                                  \
        X = ux_ / r_, Y = uy_ / r_;                                            \
    } while (0)
    qd ta = 0, tb = 1, xa, ya, xb, yb;
    A_OF(ta, xa, ya);
    A_OF(tb, xb, yb);
    qd ga = miss_q(eta, xa, ya, p, q), gb = miss_q(eta, xb, yb, p, q);
    for (int w = 0; w < 12 && (ga < 0) == (gb < 0) && ga != 0 && gb != 0; w++) {
        qd span = (qd)(1 << w);
        ta = -span, tb = 1 + span;
        A_OF(ta, xa, ya);
        A_OF(tb, xb, yb);
        ga = miss_q(eta, xa, ya, p, q), gb = miss_q(eta, xb, yb, p, q);
    }
    if (ga == 0 || (ga < 0) == (gb < 0)) {
        *ax = xa, *ay = ya; /* exact zero, or no quad bracket: keep the end */
        if (gb == 0)
            *ax = xb, *ay = yb;
        return;
    }
    int last = 0;
    for (int i = 0; i < 60 && gb != 0; i++) {
        qd tc = tb - gb * (tb - ta) / (gb - ga), xc, yc;
        if (!(tc > ta && tc < tb))
            tc = (qd)0.5L * (ta + tb);
        A_OF(tc, xc, yc);
        qd gc = miss_q(eta, xc, yc, p, q);
        if ((gc < 0) == (gb < 0)) {
            tb = tc, gb = gc;
            if (last == 1)
                ga *= (qd)0.5L;
            last = 1;
        } else {
            ta = tb, ga = gb, tb = tc, gb = gc;
            last = -1;
        }
        if (fabsq(tb - ta) < (qd)1e-30L)
            break;
    }
    A_OF(tb, *ax, *ay);
#undef A_OF
}

/* Golden-section minimum of s·g over [lo, hi]; returns θ*, *value = s·g(θ*). */
static ld golden_min(ld eta, ld p, ld q, ld s, ld lo, ld hi, ld *value)
{
    const ld r = 0.618033988749894848204586834365638118L;
    ld x1 = hi - r * (hi - lo), x2 = lo + r * (hi - lo);
    ld f1 = s * miss_at(eta, x1, p, q), f2 = s * miss_at(eta, x2, p, q);
    for (int i = 0; i < 90 && hi - lo > 1e-19L * fabsl(hi); i++) {
        if (f1 < f2) {
            hi = x2, x2 = x1, f2 = f1;
            x1 = hi - r * (hi - lo);
            f1 = s * miss_at(eta, x1, p, q);
        } else {
            lo = x1, x1 = x2, f1 = f2;
            x2 = lo + r * (hi - lo);
            f2 = s * miss_at(eta, x2, p, q);
        }
    }
    *value = f1 < f2 ? f1 : f2;
    return f1 < f2 ? x1 : x2;
}

typedef struct ref_root {
    qd ax, ay;     /* 2-D entry normal */
    ld theta;      /* its angle (for ordering and extremum searches) */
    double slope;  /* |d miss / dθ| at the root: its conditioning */
    int ambiguous; /* 0, or 1 caustic, 2 grazing */
} ref_root;

typedef struct ref_set {
    int count;
    ref_root root[MAX_ROOTS];
    int amb_count;
    ld amb_theta[MAX_ROOTS]; /* ambiguous locations without a root */
    int tangencies;          /* caustic touches within CAUSTIC_EPS */
} ref_set;

static void add_root(ref_set *rs, qd eta, ld lo, ld hi, ld p, ld q)
{
    if (rs->count >= MAX_ROOTS)
        return;
    bisect_ld((ld)eta, p, q, &lo, &hi);
    ref_root *r = &rs->root[rs->count];
    polish_q(eta, lo, hi, (qd)p, (qd)q, &r->ax, &r->ay);
    r->theta = (ld)atan2q(r->ay, r->ax);
    if (r->theta < 0)
        r->theta += 2 * PI_L;
    ld h = 1e-7L;
    r->slope = (double)fabsl((miss_at((ld)eta, r->theta + h, p, q) -
                              miss_at((ld)eta, r->theta - h, p, q)) /
                             (2 * h));
    r->ambiguous = (ld)(-r->ax) < GRAZING_COS ? 2 : 0;
    for (int i = 0; i < rs->count; i++) /* one path, found twice */
        if (fabsq(rs->root[i].ax - r->ax) + fabsq(rs->root[i].ay - r->ay) <
            (qd)1e-20L)
            return;
    rs->count++;
}

static int cmp_root(const void *a, const void *b)
{
    ld x = ((const ref_root *)a)->theta, y = ((const ref_root *)b)->theta;
    return (x > y) - (x < y);
}

/* Every refracted path from L to m = (p, q) in the 2-D frame. */
static void reference_roots(const scan_grid *g, qd n, qd p_q, qd q_q,
                            ref_set *rs)
{
    memset(rs, 0, sizeof *rs);
    qd eta_q = 1 / n;
    ld eta = (ld)eta_q, p = (ld)p_q, q = (ld)q_q;
    ld gv[GRID_MAX], nv[GRID_MAX];
    if (g->count < 2)
        return;
    for (int i = 0; i < g->count; i++)
        gv[i] = miss_ld(eta, g->ax[i], g->ay[i], p, q, &nv[i]);
    /* Grazing ends that touch m: ambiguous locations. */
    if (nv[0] > 0 && fabsl(gv[0]) < CAUSTIC_EPS)
        rs->amb_theta[rs->amb_count++] = g->theta[0];
    if (nv[g->count - 1] > 0 && fabsl(gv[g->count - 1]) < CAUSTIC_EPS)
        rs->amb_theta[rs->amb_count++] = g->theta[g->count - 1];
    for (int i = 0; i + 1 < g->count; i++) {
        if (nv[i] <= 0 || nv[i + 1] <= 0)
            continue; /* the far side: sign flips there are not roots */
        if ((gv[i] < 0) != (gv[i + 1] < 0))
            add_root(rs, eta_q, g->theta[i], g->theta[i + 1], p, q);
    }
    /* Pairs of roots hiding between two samples, and tangencies. */
    for (int k = 1; k + 1 < g->count; k++) {
        if (nv[k - 1] <= 0 || nv[k] <= 0 || nv[k + 1] <= 0)
            continue;
        ld s = gv[k] < 0 ? -1.0L : 1.0L; /* minimise s·g toward zero */
        if (s * gv[k - 1] <= 0 || s * gv[k + 1] <= 0)
            continue;
        if (!(s * gv[k] <= s * gv[k - 1] && s * gv[k] <= s * gv[k + 1]))
            continue;
        if (fabsl(gv[k]) > 1e-2L)
            continue;
        ld depth;
        ld th = golden_min(eta, p, q, s, g->theta[k - 1], g->theta[k + 1],
                           &depth);
        if (depth < 0) {
            add_root(rs, eta_q, g->theta[k - 1], th, p, q);
            add_root(rs, eta_q, th, g->theta[k + 1], p, q);
        } else if (depth < CAUSTIC_EPS && rs->amb_count < MAX_ROOTS) {
            rs->amb_theta[rs->amb_count++] = th;
            rs->tangencies++;
        }
    }
    qsort(rs->root, (size_t)rs->count, sizeof rs->root[0], cmp_root);
    /* Adjacent roots around a shallow extremum: the caustic. */
    for (int j = 0; j + 1 < rs->count; j++) {
        ld a = rs->root[j].theta, b = rs->root[j + 1].theta;
        if (b - a > 0.05L)
            continue;
        ld mid = 0.5L * (a + b);
        ld s = miss_at(eta, mid, p, q) < 0 ? 1.0L : -1.0L; /* maximise |g| */
        ld depth;
        golden_min(eta, p, q, s, a, b, &depth);
        if (-depth < CAUSTIC_EPS) {
            if (!rs->root[j].ambiguous)
                rs->root[j].ambiguous = 1;
            if (!rs->root[j + 1].ambiguous)
                rs->root[j + 1].ambiguous = 1;
        }
    }
}

/* ------------------------------------------------------------------------ */
/* Quad vectors and the independent Fresnel                                 */
/* ------------------------------------------------------------------------ */

typedef struct qv {
    qd x, y, z;
} qv;

static qv qv_of(dr_vec3 v)
{
    qv r = {(qd)v.x, (qd)v.y, (qd)v.z};
    return r;
}
static qd qv_dot(qv a, qv b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
static qv qv_axpy(qd s, qv a, qv b) /* s a + b */
{
    qv r = {s * a.x + b.x, s * a.y + b.y, s * a.z + b.z};
    return r;
}
static qv qv_scale(qd s, qv a)
{
    qv r = {s * a.x, s * a.y, s * a.z};
    return r;
}
static qv qv_unit(qv a) { return qv_scale(1 / sqrtq(qv_dot(a, a)), a); }
static qv qv_cross(qv a, qv b)
{
    qv r = {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z,
            a.x * b.y - a.y * b.x};
    return r;
}
static dr_vec3 vd_of(qv a)
{
    dr_vec3 r = {(double)a.x, (double)a.y, (double)a.z};
    return r;
}
static double vd_dist(dr_vec3 a, dr_vec3 b)
{
    double dx = a.x - b.x, dy = a.y - b.y, dz = a.z - b.z;
    return sqrt(dx * dx + dy * dy + dz * dz);
}
static qd qv_dist_d(dr_vec3 a, qv b)
{
    qv d = qv_axpy(-1, b, qv_of(a));
    return sqrtq(qv_dot(d, d));
}

/* Unpolarised transmittance from outside, 1 − (Rs + Rp)/2, with cos² θt
 * scaled by (1 + rel) (rel = 0: exact). cos² θt = (n² − 1 + cos² θi) / n²,
 * written without cancellation. */
static qd fresnel_t_rel_q(qd n, qd cos_i, qd rel)
{
    if (cos_i <= 0)
        return 0;
    if (cos_i > 1)
        cos_i = 1;
    qd cos_t = sqrtq(((n - 1) * (n + 1) + cos_i * cos_i) / (n * n) * (1 + rel));
    qd rs = (cos_i - n * cos_t) / (cos_i + n * cos_t);
    qd rp = (n * cos_i - cos_t) / (n * cos_i + cos_t);
    return 1 - (rs * rs + rp * rp) / 2;
}

static qd fresnel_t_q(qd n, qd cos_i) { return fresnel_t_rel_q(n, cos_i, 0); }

/* ------------------------------------------------------------------------ */
/* Comparison of one case                                                   */
/* ------------------------------------------------------------------------ */

typedef struct stats {
    long cases, direct_cases, refracted_cases, ref_roots, solver_paths;
    long matched, missed, spurious, caustic_ambiguous, grazing_ambiguous;
    long tangencies, tol_violations, side_wrong, lit_wrong, unsorted;
    long direct_with_ref_root, consistency_fail, count_mismatch;
    double max_t_err, max_a_err, max_t_err_well, max_a_err_well;
    double max_a_err_grazing; /* cos φ < 1e-2 */
    char worst_a[96], worst_ratio[96], worst_fresnel[96];
    double max_amb_t_err, max_resid, max_ratio;
    double max_chord, max_len, max_angle, max_fresnel, max_quartic;
    int printed;
} stats;

typedef struct sweep {
    long count, cap;
    double *err[SWEEP_LEVELS];
    long mismatch[SWEEP_LEVELS];
} sweep;

static void note(stats *st, const char *label, const char *what, double n,
                 dr_vec3 L, dr_vec3 m)
{
    if (st->printed++ < 12)
        printf("  [%s] %s: n=%.17g L=(%.17g, %.17g, %.17g) m=(%.17g, %.17g, "
               "%.17g)\n",
               label, what, n, L.x, L.y, L.z, m.x, m.y, m.z);
}

static double dmax(double a, double b) { return a > b ? a : b; }

/* Near grazing the entry normal is ill-conditioned in t, the solver's
 * variable: φ = asin(n t) moves by n δt / cos φ, and one ulp of t near 1/n
 * already spans cos φ ~ 1e-8. The bound a double t allows: */
static double grazing_bound(double n, double cos_phi)
{
    return 4 * n * DBL_EPSILON / dmax(cos_phi, 1e-8);
}

static double geo_tol_of(double n, double cos_phi)
{
    return 1e-13 + grazing_bound(n, cos_phi);
}

/* The plane of L and m as quad unit vectors; at m = ±L the X of
 * dr_hemisphere_frame (the documented convention). */
static void plane_of(dr_vec3 L, dr_vec3 m, qv *Lq, qv *Xq, qd *p, qd *q)
{
    *Lq = qv_unit(qv_of(L));
    qv mq = qv_unit(qv_of(m));
    *p = qv_dot(*Lq, mq);
    qv cr = qv_cross(*Lq, mq);
    qd sq = sqrtq(qv_dot(cr, cr));
    if (sq < (qd)1e-28L) {
        dr_vec3 tx, ty;
        dr_hemisphere_frame(L, &tx, &ty);
        qv x = qv_of(tx);
        *Xq = qv_unit(qv_axpy(-qv_dot(x, *Lq), *Lq, x));
        *q = 0;
        return;
    }
    *Xq = qv_unit(qv_axpy(-*p, *Lq, mq));
    *q = sq;
}

/* Checks one (n, L, m); expect ≥ 0 also checks the number of paths. Appends
 * exact-mode errors to the sweep when given. Returns the solver's count. */
static int run_case(const scan_grid *g, double n, dr_vec3 L, dr_vec3 m,
                    int expect, stats *st, sweep *sw, const char *label)
{
    st->cases++;
    dr_entry_result res = dr_entry_solve(n, L, m, DR_ENTRY_EXACT);
    double dot = L.x * m.x + L.y * m.y + L.z * m.z;
    qv Lq, Xq;
    qd p, q;
    plane_of(L, m, &Lq, &Xq, &p, &q);
    ref_set rs;
    reference_roots(g, (qd)n, p, q, &rs);
    int ok_count = 1;

    if (dot < 0) {
        st->direct_cases++;
        if (res.lit != DR_LIT_DIRECT || res.count != 0) {
            st->lit_wrong++;
            note(st, label, "direct point not reported direct", n, L, m);
        }
        int real = 0;
        for (int i = 0; i < rs.count; i++)
            real += !rs.root[i].ambiguous;
        if (real || rs.tangencies) {
            st->direct_with_ref_root++;
            note(st, label, "tracer reaches a point with L.m < 0", n, L, m);
        }
        return res.count;
    }
    st->refracted_cases++;
    int near_zero = dot < 1e-15; /* the sign of L·m is rounding there */
    if (!near_zero &&
        (res.lit != (res.count ? DR_LIT_REFRACTED : DR_LIT_NONE))) {
        st->lit_wrong++;
        note(st, label, "lit status disagrees with the path count", n, L, m);
    }
    for (int i = 0; i + 1 < res.count; i++)
        if (res.paths[i].t > res.paths[i + 1].t) {
            st->unsorted++;
            note(st, label, "paths not sorted by t", n, L, m);
        }

    dr_vec3 aref[MAX_ROOTS];
    qv aref_q[MAX_ROOTS];
    for (int r = 0; r < rs.count; r++) {
        aref_q[r] = qv_axpy(rs.root[r].ax, Lq, qv_scale(rs.root[r].ay, Xq));
        aref[r] = vd_of(aref_q[r]);
        st->ref_roots++;
        if (rs.root[r].ambiguous == 1)
            st->caustic_ambiguous++;
        if (rs.root[r].ambiguous == 2)
            st->grazing_ambiguous++;
    }
    st->tangencies += rs.tangencies;
    st->solver_paths += res.count;

    /* Greedy matching, closest pairs first. */
    int ref_of[DR_ENTRY_MAX_PATHS], path_of[MAX_ROOTS];
    for (int j = 0; j < DR_ENTRY_MAX_PATHS; j++)
        ref_of[j] = -1;
    for (int r = 0; r < MAX_ROOTS; r++)
        path_of[r] = -1;
    double qd_m = (double)q; /* |L × m|: the azimuth's conditioning */
    for (;;) {
        double best = INFINITY;
        int bj = -1, br = -1;
        for (int j = 0; j < res.count && j < DR_ENTRY_MAX_PATHS; j++) {
            if (ref_of[j] >= 0)
                continue;
            for (int r = 0; r < rs.count; r++) {
                if (path_of[r] >= 0)
                    continue;
                double d = vd_dist(res.paths[j].entry_normal, aref[r]);
                double tol = MATCH_TOL + 1e-14 / (rs.root[r].slope + 1e-300) +
                             (qd_m > 0 ? 1e-14 / qd_m : 0) +
                             grazing_bound(n, (double)-rs.root[r].ax);
                if (d <= tol && d < best)
                    best = d, bj = j, br = r;
            }
        }
        if (bj < 0)
            break;
        ref_of[bj] = br;
        path_of[br] = bj;
    }
    for (int r = 0; r < rs.count; r++)
        if (path_of[r] < 0 && !rs.root[r].ambiguous) {
            st->missed++;
            ok_count = 0;
            note(st, label, "reference path missed by the solver", n, L, m);
        }
    for (int j = 0; j < res.count; j++) {
        if (ref_of[j] >= 0)
            continue;
        int excused = 0;
        for (int r = 0; r < rs.count; r++)
            if (rs.root[r].ambiguous &&
                vd_dist(res.paths[j].entry_normal, aref[r]) < AMBIGUOUS_RADIUS)
                excused = 1;
        for (int k = 0; k < rs.amb_count; k++) {
            qv a = qv_axpy(cosq((qd)rs.amb_theta[k]), Lq,
                           qv_scale(sinq((qd)rs.amb_theta[k]), Xq));
            if ((double)qv_dist_d(res.paths[j].entry_normal, a) <
                AMBIGUOUS_RADIUS)
                excused = 1;
        }
        if (!excused) {
            st->spurious++;
            ok_count = 0;
            note(st, label, "solver path the tracer does not find", n, L, m);
        }
    }
    if (expect >= 0 && res.count != expect) {
        st->count_mismatch++;
        printf("  [%s] expected %d paths, solver %d, tracer %d (n=%.17g)\n",
               label, expect, res.count, rs.count, n);
    }

    qv mq = qv_unit(qv_of(m));
    for (int j = 0; j < res.count; j++) {
        const dr_entry_path *pa = &res.paths[j];
        st->max_resid = dmax(st->max_resid, fabs(pa->residual));
        /* Consistency of the path with itself, in quad. */
        qv a = qv_unit(qv_of(pa->entry_normal));
        qv chord = qv_axpy(-1, a, mq);
        qd len = sqrtq(qv_dot(chord, chord));
        qd tq = (qd)pa->t;
        qd cos_beta = sqrtq(1 - tq * tq);
        double e_len = (double)dmax((double)fabsq((qd)pa->length - len),
                                    (double)fabsq((qd)pa->length - 2 * cos_beta));
        double e_chord =
            len > 0 ? (double)qv_dist_d(pa->chord_dir, qv_scale(1 / len, chord))
                    : 0;
        qd cos_phi = -qv_dot(Lq, a);
        double e_ang = (double)fabsq(sinq((qd)pa->phi) - n * tq);
        e_ang = dmax(e_ang, (double)fabsq(sinq((qd)pa->beta) - tq));
        double e_cos = (double)fabsq(cosq((qd)pa->phi) - cos_phi);
        double e_fr = dmax(0, fminl(fabsl((ld)(fresnel_t_q((qd)n, cos_phi) -
                                               (qd)pa->transmission)),
                                    fabsl((ld)(fresnel_t_q((qd)n, cosq((qd)pa->phi)) -
                                               (qd)pa->transmission))));
        st->max_len = dmax(st->max_len, e_len);
        st->max_chord = dmax(st->max_chord, e_chord * (double)len);
        st->max_angle = dmax(st->max_angle, e_ang);
        if (e_fr > st->max_fresnel)
            snprintf(st->worst_fresnel, sizeof st->worst_fresnel, "%s", label);
        st->max_fresnel = dmax(st->max_fresnel, e_fr);
        /* T is steep in cos φ near grazing for n → 1: allow the slope times
         * the path's own angular uncertainty. */
        qd dc = cos_phi * (qd)1e-6L + (qd)1e-30L;
        double fr_slope = (double)fabsq((fresnel_t_q((qd)n, cos_phi + dc) -
                                         fresnel_t_q((qd)n, cos_phi)) / dc);
        /* A double evaluation of cos² θt = 1 − sin² φ / n² is good to a few
         * ulps of 1, a large relative error when n → 1 near grazing. */
        qd ct2 = ((qd)n * (qd)n - 1 + cos_phi * cos_phi) / ((qd)n * (qd)n);
        qd rel = 4 * (qd)DBL_EPSILON / (ct2 + (qd)1e-300L);
        double fr_cancel = (double)fabsq(fresnel_t_rel_q((qd)n, cos_phi, rel) -
                                         fresnel_t_q((qd)n, cos_phi));
        double fr_tol = 1e-12 + 2 * fr_slope * geo_tol_of(n, (double)cos_phi) +
                        fr_cancel;
        /* A root within an ulp of t = 1/n rounds to exact grazing, where T = 0
         * by continuity (n > 1); at n = 1 that limit is 1 instead. */
        if (pa->transmission == 0 && cos(pa->phi) < 1e-15)
            fr_tol = 1;
        /* cos φ from the returned φ loses 1e-16 / cos φ near grazing. */
        double cos_tol = 1e-13 + 1e-15 / dmax((double)cos_phi, 1e-300);
        double geo_tol = geo_tol_of(n, (double)cos_phi);
        if (e_len > geo_tol || e_chord * (double)len > geo_tol || e_ang > 1e-13 ||
            e_cos > cos_tol || e_fr > fr_tol) {
            st->consistency_fail++;
            note(st, label, "path inconsistent with itself", n, L, m);
            if (st->printed <= 12)
                printf("    length %.3g chord %.3g angles %.3g cos %.3g "
                       "Fresnel %.3g at cos phi %.3g, t %.17g\n",
                       e_len, e_chord * (double)len, e_ang, e_cos, e_fr,
                       (double)cos_phi, pa->t);
        }
        if (ref_of[j] < 0)
            continue;
        int r = ref_of[j];
        const ref_root *rr = &rs.root[r];
        qd t_ref = fabsq(rr->ay) / (qd)n; /* sin φ / n */
        double et = (double)fabsq(tq - t_ref);
        double ea = (double)qv_dist_d(pa->entry_normal, aref_q[r]);
        if (rr->ambiguous) {
            st->max_amb_t_err = dmax(st->max_amb_t_err, et);
            continue;
        }
        st->matched++;
        if (fabsq(rr->ay) > (qd)1e-9L) {
            int side = rr->ay > 0 ? 1 : -1;
            if (pa->side != side) {
                st->side_wrong++;
                note(st, label, "wrong side", n, L, m);
            }
        }
        st->max_t_err = dmax(st->max_t_err, et);
        if (ea > st->max_a_err)
            snprintf(st->worst_a, sizeof st->worst_a, "%s", label);
        st->max_a_err = dmax(st->max_a_err, ea);
        int well = rr->slope > 1e-3 && qd_m > 1e-3 && -rr->ax > (qd)1e-2L;
        if (-rr->ax < (qd)1e-2L)
            st->max_a_err_grazing = dmax(st->max_a_err_grazing, ea);
        if (well) {
            st->max_t_err_well = dmax(st->max_t_err_well, et);
            st->max_a_err_well = dmax(st->max_a_err_well, ea);
        }
        /* Conditioning-aware bound: a double solve perturbs the miss by a
         * few ulps (by the grazing bound near grazing, where asin(n t)
         * amplifies the rounding of n t), which moves the root by that over
         * the slope; the azimuth of the plane costs ulps over |L × m|. */
        double gb = grazing_bound(n, (double)-rr->ax);
        double tol = 1e-12 + (64 * DBL_EPSILON + gb) / (rr->slope + 1e-300) +
                     (qd_m > 0 ? 16 * DBL_EPSILON / qd_m : 0) + gb;
        double ratio = dmax(et, ea) / tol;
        if (ratio > st->max_ratio)
            snprintf(st->worst_ratio, sizeof st->worst_ratio, "%s", label);
        st->max_ratio = dmax(st->max_ratio, ratio);
        if (ratio > 1) {
            st->tol_violations++;
            note(st, label, "error above its conditioning bound", n, L, m);
            if (st->printed <= 12)
                printf("    t error %.3g, entry-normal error %.3g, bound %.3g "
                       "(slope %.3g, cos phi %.3g, |L x m| %.3g)\n",
                       et, ea, tol, rr->slope, (double)-rr->ax, qd_m);
        }
        /* The quartic and the residual at the reference root. */
        qd c = (rr->ay > 0 ? 1 : -1) * q; /* ±cos ξ */
        double f = dr_entry_quartic(n, (double)c, (double)t_ref);
        double rsd = dr_entry_residual(n, (double)c, (double)t_ref);
        st->max_quartic = dmax(st->max_quartic, dmax(fabs(f), fabs(rsd)) *
                                                    dmax(rr->slope, 1e-3));
        if (sw && sw->count < sw->cap) {
            sw->err[SWEEP_LEVELS - 1][sw->count] = et;
            for (int k = 0; k + 1 < SWEEP_LEVELS; k++) {
                dr_entry_result rk =
                    dr_entry_solve(n, L, m, sweep_iterations[k]);
                if (rk.count != res.count)
                    sw->mismatch[k]++;
                /* The nearest path on the same side (the initial guesses
                 * can sit far from the root). */
                double best = 1.0;
                for (int i = 0; i < rk.count; i++)
                    if (rk.paths[i].side == pa->side)
                        best = fmin(best,
                                    (double)fabsq((qd)rk.paths[i].t - t_ref));
                sw->err[k][sw->count] = best;
            }
            sw->count++;
        }
    }
    return ok_count ? res.count : -1;
}

/* ------------------------------------------------------------------------ */
/* Case generators                                                          */
/* ------------------------------------------------------------------------ */

static dr_vec3 random_dir(th_rng *rng)
{
    double z = 2 * th_uniform(rng) - 1;
    double az = 2 * (double)PI_L * th_uniform(rng);
    double r = sqrt(fmax(0, 1 - z * z));
    dr_vec3 v = {r * cos(az), r * sin(az), z};
    return v;
}

static dr_vec3 unit_d(dr_vec3 v)
{
    double s = 1 / sqrt(v.x * v.x + v.y * v.y + v.z * v.z);
    dr_vec3 r = {v.x * s, v.y * s, v.z * s};
    return r;
}

/* A unit vector perpendicular to L, random azimuth. */
static dr_vec3 random_perp(th_rng *rng, dr_vec3 L)
{
    for (;;) {
        dr_vec3 r = random_dir(rng);
        double d = r.x * L.x + r.y * L.y + r.z * L.z;
        dr_vec3 p = {r.x - d * L.x, r.y - d * L.y, r.z - d * L.z};
        if (p.x * p.x + p.y * p.y + p.z * p.z > 1e-2)
            return unit_d(p);
    }
}

/* m = sin ξ L + cos ξ X in quad, rounded. */
static dr_vec3 point_at_xi(dr_vec3 L, dr_vec3 X, qd xi)
{
    qv v = qv_axpy(sinq(xi), qv_of(L), qv_scale(cosq(xi), qv_of(X)));
    return vd_of(qv_unit(v));
}

/* The forward trace of an entry at incidence φ on side s: the point reached. */
static dr_vec3 point_from_entry(dr_vec3 L, dr_vec3 X, qd n, qd phi, int s)
{
    qd ax = -cosq(phi), ay = s * sinq(phi), ex, ey;
    trace_q(1 / n, ax, ay, &ex, &ey);
    return vd_of(qv_unit(qv_axpy(ex, qv_of(L), qv_scale(ey, qv_of(X)))));
}

/* ξ(φ) traced: angle of the exit point, sin ξ = e·L, cos ξ = e·X, entry on
 * the +X side. */
static qd traced_deviation(qd n, qd phi)
{
    qd ex, ey;
    trace_q(1 / n, -cosq(phi), sinq(phi), &ex, &ey);
    return atan2q(ex, ey);
}

static qd turning_phi_q(qd n) { return acosq(sqrtq((n * n - 1) / 3)); }

/* ------------------------------------------------------------------------ */
/* Parts                                                                    */
/* ------------------------------------------------------------------------ */

static void test_worked_figures(void)
{
    static const struct {
        double n, phi1, xi_min, xi_90;
    } rows[] = {{1.33, 59.58, 68.74, 82.49},
                {1.5, 49.80, 78.58, 96.38},
                {1.7, 37.46, 85.53, 107.94},
                {2.0, -1, -1, 120.00},
                {2.1, -1, -1, 123.13}};
    const double deg = 180 / (double)PI_L;
    double worst_table = 0, worst_dev = 0, worst_turn = 0;
    for (size_t i = 0; i < sizeof rows / sizeof rows[0]; i++) {
        double n = rows[i].n;
        double t1 = dr_entry_turning_t(n);
        double xi90 = dr_entry_deviation(n, (double)PI_L / 2) * deg;
        worst_table = dmax(worst_table, fabs(xi90 - rows[i].xi_90));
        if (rows[i].phi1 > 0) {
            double phi1 = asin(n * t1) * deg;
            double ximin = dr_entry_deviation(n, asin(n * t1)) * deg;
            worst_table = dmax(worst_table, fabs(phi1 - rows[i].phi1));
            worst_table = dmax(worst_table, fabs(ximin - rows[i].xi_min));
            worst_turn = dmax(worst_turn,
                              fabs((double)(asinq((qd)n * (qd)t1) -
                                            turning_phi_q((qd)n))));
        } else {
            th_check(t1 == 0, "dr_entry_turning_t(%g) = %g, expected 0", n, t1);
        }
    }
    th_measure_le("method.md 5.3 table vs deviation/turning_t (deg)",
                  worst_table, 0.01);
    th_measure_le("turning point phi vs acos(sqrt((n^2-1)/3)) (rad)",
                  worst_turn, 1e-13);
    th_check(dr_entry_turning_t(1.0) == 1.0, "turning_t(1) = 1/n");
    th_check(dr_entry_turning_t(4.0) == 0.0, "turning_t(4) = 0");
    /* The deviation against the tracer over a grid of n and φ. */
    for (int a = 0; a <= 40; a++) {
        double n = 1 + 3 * a / 40.0 + (a == 0 ? 1e-6 : 0);
        for (int b = 0; b <= 200; b++) {
            double phi = (double)PI_L / 2 * b / 200.0;
            double d = dr_entry_deviation(n, phi) -
                       (double)traced_deviation((qd)n, (qd)phi);
            worst_dev = dmax(worst_dev, fabs(d));
        }
    }
    th_measure_le("dr_entry_deviation vs traced exit angle (rad)", worst_dev,
                  1e-13);
    /* The turning point is the minimum of the traced deviation. */
    double worst_min = 0;
    for (int a = 1; a < 40; a++) {
        double n = 1 + a / 40.0;
        double t1 = dr_entry_turning_t(n);
        qd phi1 = asinq((qd)n * (qd)t1), h = (qd)1e-4L;
        qd x0 = traced_deviation((qd)n, phi1);
        qd dl = traced_deviation((qd)n, phi1 - h) - x0;
        qd dr = traced_deviation((qd)n, phi1 + h) - x0;
        worst_min = dmax(worst_min, (double)(-(dl < dr ? dl : dr)));
    }
    th_measure_le("traced deviation below its value at turning_t", worst_min,
                  1e-15);
}

static void print_stats(const char *name, const stats *st, int strict)
{
    printf("%s: %ld cases (%ld direct, %ld with L.m >= 0), %ld reference "
           "paths, %ld solver paths, %ld matched\n",
           name, st->cases, st->direct_cases, st->refracted_cases,
           st->ref_roots, st->solver_paths, st->matched);
    printf("  caustic-ambiguous roots %ld, grazing-ambiguous %ld, tangencies "
           "within %.0Le %ld\n",
           st->caustic_ambiguous, st->grazing_ambiguous, CAUSTIC_EPS,
           st->tangencies);
    char buf[160];
#define MEASURE(what, v, lim)                                                   \
    do {                                                                       \
        snprintf(buf, sizeof buf, "%s %s", name, what);                        \
        th_measure_le(buf, (double)(v), lim);                                  \
    } while (0)
    MEASURE("paths missed", st->missed, 0);
    MEASURE("spurious paths", st->spurious, 0);
    MEASURE("wrong lit status", st->lit_wrong, 0);
    MEASURE("direct points the tracer reaches", st->direct_with_ref_root, 0);
    MEASURE("unsorted results", st->unsorted, 0);
    MEASURE("wrong side", st->side_wrong, 0);
    MEASURE("path count differs from expected", st->count_mismatch, 0);
    MEASURE("inconsistent paths", st->consistency_fail, 0);
    MEASURE("errors above the conditioning bound", st->tol_violations, 0);
    MEASURE("max error / conditioning bound", st->max_ratio, 1);
    if (strict) {
        MEASURE("max t error (well-conditioned)", st->max_t_err_well, 1e-12);
        MEASURE("max entry-normal error (well-cond., cos phi > 1e-2)",
                st->max_a_err_well, 1e-12);
    }
    printf("  max t error (all matched) %.3g, max entry-normal error %.3g "
           "(%.3g with cos phi < 1e-2), ambiguous-root t error %.3g\n",
           st->max_t_err, st->max_a_err, st->max_a_err_grazing,
           st->max_amb_t_err);
    printf("  max |residual| %.3g, consistency: length %.3g chord %.3g "
           "angles %.3g Fresnel %.3g, quartic/residual at ref root %.3g\n",
           st->max_resid, st->max_len, st->max_chord, st->max_angle,
           st->max_fresnel, st->max_quartic);
    printf("  worst entry normal in [%s], worst error/bound in [%s], worst "
           "Fresnel in [%s]\n",
           st->worst_a, st->worst_ratio, st->worst_fresnel);
#undef MEASURE
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static void random_cases(const scan_grid *g, long count)
{
    th_rng rng = th_rng_seeded(20240611);
    stats st;
    memset(&st, 0, sizeof st);
    sweep sw;
    memset(&sw, 0, sizeof sw);
    sw.cap = 4 * count;
    for (int k = 0; k < SWEEP_LEVELS; k++)
        sw.err[k] = malloc((size_t)sw.cap * sizeof(double));
    static const double fixed_n[3] = {1.33, 1.5, 2.0};
    stats dst;
    memset(&dst, 0, sizeof dst);
    for (long i = 0; i < count; i++) {
        double n;
        if (th_uniform(&rng) < 0.5)
            n = exp(log(4.0) * th_uniform(&rng));
        else
            n = fixed_n[(int)(3 * th_uniform(&rng)) % 3];
        dr_vec3 L = random_dir(&rng), m;
        if (th_uniform(&rng) < 0.5) {
            m = random_dir(&rng);
            double d = L.x * m.x + L.y * m.y + L.z * m.z;
            if (d < 0) {
                if (i % 4 == 0) { /* the shadowed mirror image: direct */
                    run_case(g, n, L, m, -1, &dst, NULL, "random direct");
                }
                m.x = -m.x, m.y = -m.y, m.z = -m.z;
            }
        } else { /* ξ uniform in [30°, 90°]: where the paths are */
            double xi = (30 + 60 * th_uniform(&rng)) * (double)DEG_L;
            m = point_at_xi(L, random_perp(&rng, L), (qd)xi);
        }
        run_case(g, n, L, m, -1, &st, &sw, "random");
    }
    print_stats("random", &st, 1);
    print_stats("random L.m<0", &dst, 0);

    printf("entry solve error vs iterations (%ld reference paths):\n",
           sw.count);
    printf("  %-10s %-12s %-12s %s\n", "iterations", "max |dt|", "median |dt|",
           "count differs from exact");
    double med[SWEEP_LEVELS];
    for (int k = 0; k < SWEEP_LEVELS; k++) {
        qsort(sw.err[k], (size_t)sw.count, sizeof(double), cmp_double);
        double mx = sw.count ? sw.err[k][sw.count - 1] : 0;
        med[k] = sw.count ? sw.err[k][sw.count / 2] : 0;
        char it[16];
        if (sweep_iterations[k] == DR_ENTRY_EXACT)
            snprintf(it, sizeof it, "exact");
        else
            snprintf(it, sizeof it, "%d", sweep_iterations[k]);
        printf("  %-10s %-12.3g %-12.3g %ld\n", it, mx, med[k],
               sweep_iterations[k] == DR_ENTRY_EXACT ? 0L : sw.mismatch[k]);
    }
    th_measure_le("exact mode max t error over the random set",
                  sw.count ? sw.err[SWEEP_LEVELS - 1][sw.count - 1] : 1,
                  1e-12);
    double worst_rise = 0;
    for (int k = 0; k + 1 < SWEEP_LEVELS; k++)
        worst_rise = dmax(worst_rise, med[k + 1] - med[k]);
    th_measure_le("median t error rise from one iteration count to the next",
                  worst_rise, 2 * DBL_EPSILON * 0.25);
    for (int k = 0; k < SWEEP_LEVELS; k++)
        free(sw.err[k]);
}

static void hard_cases(const scan_grid *g)
{
    stats st;
    memset(&st, 0, sizeof st);
    th_rng rng = th_rng_seeded(77);
    char label[96];

    /* m = L: the antipode of the light. */
    static const struct {
        double n;
        int expect;
    } axial[] = {{1.33, 1}, {1.5, 3}, {1.9, 3}, {4.0, 1},
                 {1.0001, 1}, {1 + 1e-9, 1}, {1.0, 1}};
    for (size_t i = 0; i < sizeof axial / sizeof axial[0]; i++)
        for (int rep = 0; rep < 4; rep++) {
            dr_vec3 L = random_dir(&rng);
            if (rep == 0)
                L.x = 0, L.y = 0, L.z = 1;
            snprintf(label, sizeof label, "m = L, n = %.10g", axial[i].n);
            run_case(g, axial[i].n, L, L, axial[i].expect, &st, NULL, label);
        }
    /* n = 2 at m = L: a fourfold root at t = 0 (the paraxial focus lies on
     * the sphere); only the count and t ≈ 0 are required. */
    {
        dr_vec3 L = {0, 0, 1};
        dr_entry_result r = dr_entry_solve(2.0, L, L, DR_ENTRY_EXACT);
        th_check(r.count == 1, "n = 2, m = L: %d paths, expected 1", r.count);
        double t0 = r.count ? r.paths[0].t : 1;
        printf("n = 2, m = L: %d path(s), t = %.3g (exact 0)\n", r.count, t0);
        th_measure_le("n = 2, m = L: t of the axial path", fabs(t0), 1e-4);
    }
    /* m next to L: the plane is that of L and m. */
    static const double offsets[] = {1e-3, 1e-6, 1e-9};
    for (size_t i = 0; i < 3; i++) {
        dr_vec3 L = random_dir(&rng), X = random_perp(&rng, L);
        dr_vec3 m = point_at_xi(L, X, (qd)(PI_L / 2) - (qd)offsets[i]);
        snprintf(label, sizeof label, "m = L rotated %g, n = 1.5", offsets[i]);
        run_case(g, 1.5, L, m, 3, &st, NULL, label);
        run_case(g, 1.9, L, m, 3, &st, NULL, label);
        run_case(g, 1.33, L, m, 1, &st, NULL, label);
    }
    /* n = 1.5, ξ = 85°: three paths (method.md §5.3). */
    for (int rep = 0; rep < 8; rep++) {
        dr_vec3 L = random_dir(&rng), X = random_perp(&rng, L);
        run_case(g, 1.5, L, point_at_xi(L, X, (qd)(85 * DEG_L)), 3, &st, NULL,
                 "n = 1.5, xi = 85 deg");
    }
    /* Boundaries of the lit band: the caustic ξ(φ₁) and the grazing end
     * ξ(90°), on them and 1e-6, 1e-9 (relative) either side. Expected counts
     * come from method.md's table reasoning for n = 1.33 and 1.5. */
    static const double ns[] = {1.33, 1.5, 1.7, 1.9, 1.0001, 1 + 1e-9, 1.99};
    static const double deltas[] = {0, 1e-6, -1e-6, 1e-9, -1e-9, 1e-3, -1e-3};
    for (size_t i = 0; i < sizeof ns / sizeof ns[0]; i++) {
        qd n = (qd)ns[i];
        qd xi_min = traced_deviation(n, turning_phi_q(n));
        qd xi_90 = traced_deviation(n, acosq(-1) / 2);
        for (size_t d = 0; d < sizeof deltas / sizeof deltas[0]; d++)
            for (int which = 0; which < 2; which++) {
                dr_vec3 L = random_dir(&rng), X = random_perp(&rng, L);
                qd base = which ? xi_90 : xi_min;
                qd xi = base * (1 + (qd)deltas[d]);
                int expect = -1;
                if (ns[i] == 1.33 && fabs(deltas[d]) >= 1e-6)
                    expect = which == 0 ? (deltas[d] > 0 ? 2 : 0)
                                        : (deltas[d] > 0 ? 1 : 2);
                if (ns[i] == 1.5 && fabs(deltas[d]) >= 1e-6)
                    expect = which == 0 ? (deltas[d] > 0 ? 2 : 0)
                                        : (deltas[d] > 0 ? 2 : 3);
                snprintf(label, sizeof label, "n = %.10g, xi = %s*(1%+g)",
                         ns[i], which ? "xi(90)" : "xi_min", deltas[d]);
                run_case(g, ns[i], L, point_at_xi(L, X, xi), expect, &st, NULL,
                         label);
            }
    }
    /* Forward-traced points: grazing entry φ → 90°, near-axial entry,
     * n → 1, n = 2, n = 4; the traced path must be among the solver's. */
    static const double fn[] = {1.0001, 1 + 1e-9, 1.33, 1.5, 2.0, 4.0, 1.0};
    static const double dphi[] = {1e-1, 1e-2, 1e-4, 1e-6, 1e-8};
    for (size_t i = 0; i < sizeof fn / sizeof fn[0]; i++)
        for (size_t k = 0; k < sizeof dphi / sizeof dphi[0]; k++)
            for (int s = -1; s <= 1; s += 2) {
                dr_vec3 L = random_dir(&rng), X = random_perp(&rng, L);
                qd half = acosq(-1) / 2;
                snprintf(label, sizeof label, "traced n=%.10g phi=90-%g", fn[i],
                         dphi[k]);
                run_case(g, fn[i], L,
                         point_from_entry(L, X, (qd)fn[i], half - (qd)dphi[k], s),
                         -1, &st, NULL, label);
                snprintf(label, sizeof label, "traced n=%.10g phi=%g", fn[i],
                         dphi[k]);
                run_case(g, fn[i], L,
                         point_from_entry(L, X, (qd)fn[i], (qd)dphi[k], s), -1,
                         &st, NULL, label);
            }
    /* Random points for the extreme indices. */
    static const double en[] = {1.0, 1 + 1e-9, 1.0001, 2.0, 4.0};
    for (size_t i = 0; i < sizeof en / sizeof en[0]; i++)
        for (int rep = 0; rep < 400; rep++) {
            dr_vec3 L = random_dir(&rng), X = random_perp(&rng, L);
            double xi = (double)PI_L / 2 * th_uniform(&rng);
            if (rep % 4 == 0)
                xi = xi * 1e-3; /* near the equator: where n → 1 lights */
            snprintf(label, sizeof label, "n = %.10g random", en[i]);
            run_case(g, en[i], L, point_at_xi(L, X, (qd)xi), -1, &st, NULL,
                     label);
        }
    /* Points with L·m < 0 (direct), including m = −L and the equator. */
    for (int rep = 0; rep < 200; rep++) {
        dr_vec3 L = random_dir(&rng), X = random_perp(&rng, L);
        double xi = -(double)PI_L / 2 * th_uniform(&rng);
        if (rep < 3)
            xi = rep == 0 ? -(double)PI_L / 2 : -1e-12;
        run_case(g, rep % 2 ? 1.5 : 1 + 1e-9, L, point_at_xi(L, X, (qd)xi), 0,
                 &st, NULL, "direct");
    }
    print_stats("hard", &st, 0);
}

int main(void)
{
    static scan_grid grid;
    grid_build(&grid);
    test_worked_figures();
    hard_cases(&grid);
    random_cases(&grid, 100000);
    return th_finish("test_optics_entry");
}
