/* entry_reference.h — the brute-force reference of the entry-point tests
 * (test_entry_*.c): every refracted path from the light to a point of the
 * sphere, found by a tracer that shares no code with dr_entry_solve, and the
 * __float128 vectors and Fresnel transmittance the checks use.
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
 */
#ifndef DROPREF_TEST_ENTRY_REFERENCE_H
#define DROPREF_TEST_ENTRY_REFERENCE_H

#include <float.h>
#include <math.h>
#include "quad_ref.h"
#include <stdlib.h>
#include <string.h>

#include "dropref/dr_optics.h"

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

enum { GRID_MAX = 1400, MAX_ROOTS = 16 };

/* ------------------------------------------------------------------------ */
/* The 2-D tracer. Frame: L = (1, 0), X = (0, 1); entry normal a = (cos θ,   */
/* sin θ) with θ ∈ [π/2, 3π/2] so that L·a ≤ 0; m = (sin ξ, cos ξ) = (p, q). */
/* ------------------------------------------------------------------------ */

/* Exit point of the refracted ray entering at the unit normal (ax, ay). */
static inline void trace_ld(ld eta, ld ax, ld ay, ld *ex, ld *ey)
{
    ld cos_phi = -ax;
    ld cos_beta = sqrtl(1.0L - eta * eta * ay * ay);
    ld k = eta * cos_phi - cos_beta; /* d = eta L + k a */
    ld dx = eta + k * ax, dy = k * ay;
    *ex = ax + 2.0L * cos_beta * dx; /* chord length −2 a·d = 2 cos β */
    *ey = ay + 2.0L * cos_beta * dy;
}

static inline void trace_q(qd eta, qd ax, qd ay, qd *ex, qd *ey)
{
    qd cos_phi = -ax;
    qd cos_beta = sqrtq(1 - eta * eta * ay * ay);
    qd k = eta * cos_phi - cos_beta;
    qd dx = eta + k * ax, dy = k * ay;
    *ex = ax + 2 * cos_beta * dx;
    *ey = ay + 2 * cos_beta * dy;
}

/* Signed miss: sin of the angle from the exit point to m; *near = e·m. */
static inline ld miss_ld(ld eta, ld ax, ld ay, ld p, ld q, ld *near)
{
    ld ex, ey;
    trace_ld(eta, ax, ay, &ex, &ey);
    *near = ex * p + ey * q;
    return ex * q - ey * p;
}

static inline qd miss_q(qd eta, qd ax, qd ay, qd p, qd q)
{
    qd ex, ey;
    trace_q(eta, ax, ay, &ex, &ey);
    return ex * q - ey * p;
}

static inline ld miss_at(ld eta, ld theta, ld p, ld q)
{
    ld near;
    return miss_ld(eta, cosl(theta), sinl(theta), p, q, &near);
}

typedef struct scan_grid {
    int count;
    ld theta[GRID_MAX], ax[GRID_MAX], ay[GRID_MAX];
} scan_grid;

static inline int cmp_ld(const void *a, const void *b)
{
    ld x = *(const ld *)a, y = *(const ld *)b;
    return (x > y) - (x < y);
}

/* Uniform steps plus geometric refinement toward grazing (θ = π/2, 3π/2,
 * where features shrink like sqrt(n − 1)) and toward the axis (θ = π, where
 * the turning point sits for n → 2). */
static inline void grid_build(scan_grid *g)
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
static inline void bisect_ld(ld eta, ld p, ld q, ld *lo, ld *hi)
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
static inline void polish_q(qd eta, ld th_lo, ld th_hi, qd p, qd q, qd *ax, qd *ay)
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
static inline ld golden_min(ld eta, ld p, ld q, ld s, ld lo, ld hi, ld *value)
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

static inline void add_root(ref_set *rs, qd eta, ld lo, ld hi, ld p, ld q)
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

static inline int cmp_root(const void *a, const void *b)
{
    ld x = ((const ref_root *)a)->theta, y = ((const ref_root *)b)->theta;
    return (x > y) - (x < y);
}

/* Every refracted path from L to m = (p, q) in the 2-D frame. */
static inline void reference_roots(const scan_grid *g, qd n, qd p_q, qd q_q,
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

static inline qv qv_of(dr_vec3 v)
{
    qv r = {(qd)v.x, (qd)v.y, (qd)v.z};
    return r;
}
static inline qd qv_dot(qv a, qv b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
static inline qv qv_axpy(qd s, qv a, qv b) /* s a + b */
{
    qv r = {s * a.x + b.x, s * a.y + b.y, s * a.z + b.z};
    return r;
}
static inline qv qv_scale(qd s, qv a)
{
    qv r = {s * a.x, s * a.y, s * a.z};
    return r;
}
static inline qv qv_unit(qv a) { return qv_scale(1 / sqrtq(qv_dot(a, a)), a); }
static inline qv qv_cross(qv a, qv b)
{
    qv r = {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z,
            a.x * b.y - a.y * b.x};
    return r;
}
static inline dr_vec3 vd_of(qv a)
{
    dr_vec3 r = {(double)a.x, (double)a.y, (double)a.z};
    return r;
}
static inline double vd_dist(dr_vec3 a, dr_vec3 b)
{
    double dx = a.x - b.x, dy = a.y - b.y, dz = a.z - b.z;
    return sqrt(dx * dx + dy * dy + dz * dz);
}
static inline qd qv_dist_d(dr_vec3 a, qv b)
{
    qv d = qv_axpy(-1, b, qv_of(a));
    return sqrtq(qv_dot(d, d));
}

/* Unpolarised transmittance from outside, 1 − (Rs + Rp)/2, with cos² θt
 * scaled by (1 + rel) (rel = 0: exact). cos² θt = (n² − 1 + cos² θi) / n²,
 * written without cancellation. */
static inline qd fresnel_t_rel_q(qd n, qd cos_i, qd rel)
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

static inline qd fresnel_t_q(qd n, qd cos_i) { return fresnel_t_rel_q(n, cos_i, 0); }

#endif
