/* test_connection.c — the external connection (dr_connect_external,
 * model.md §13) against references that share no code with it:
 *
 *  1. roots: a long-double tracer walks the impact parameter over the
 *     whole disk in the plane of L and the point, refracts and reflects by
 *     vector Snell's law, and bisects the sign changes of the miss (the
 *     signed distance from the point to the exit line); every reference
 *     path must be found and no other returned;
 *  2. the path density: a 3-D count (orders −1 … 7, n up to 4, points up to
 *     30 radii) — a jittered grid of parallel rays over
 *     the sphere's disk is traced (vector Snell, double) and the rays whose
 *     exit line passes within ε of the point are counted: count · (area per
 *     ray) / (π ε²) is Σ dω_x/dω_L over the paths, with a statistical error
 *     the test derives from the count;
 *  3. the s/p Fresnel products against __float128 Fresnel equations;
 *  4. the §6 entry solve: for a point just outside the surface, the order-0
 *     paths enter where dr_entry_solve says light enters to reach it.
 */
#include <float.h>
#include <math.h>
#include "quad_ref.h"
#include <stdio.h>

#include "dropref/dr_optics.h"
#include "harness.h"

__extension__ typedef __float128 quad;
typedef long double ld;

typedef struct lv {
    ld x, y;
} lv;
static lv lmk(ld x, ld y) { lv r = {x, y}; return r; }
static ld ldot(lv a, lv b) { return a.x * b.x + a.y * b.y; }
static lv ladd(lv a, lv b) { return lmk(a.x + b.x, a.y + b.y); }
static lv lscl(lv a, ld s) { return lmk(a.x * s, a.y * s); }

/* Vector Snell: d unit, nrm unit facing the incident side, eta = n1/n2. */
static int lrefract(lv d, lv nrm, ld eta, lv *out)
{
    ld ci = -ldot(d, nrm);
    ld s2 = eta * eta * (1 - ci * ci);
    if (s2 > 1)
        return 0;
    *out = ladd(lscl(d, eta), lscl(nrm, eta * ci - sqrtl(1 - s2)));
    return 1;
}

/* Traces the ray of direction (1, 0) at impact parameter b through the unit
 * circle with k internal reflections: exit point and direction. */
static void ltrace(ld n, int k, ld b, lv *exit_p, lv *exit_d)
{
    lv p = lmk(-sqrtl(1 - b * b), b), d = lmk(1, 0), t;
    if (k < 0) { /* the external reflection */
        *exit_p = p;
        *exit_d = ladd(d, lscl(p, -2 * ldot(d, p)));
        return;
    }
    lrefract(d, p, 1 / n, &t);
    d = t;
    for (int i = 0; i <= k; i++) {
        ld len = -2 * ldot(p, d); /* the far root from a point on the circle */
        p = ladd(p, lscl(d, len));
        ld r = sqrtl(ldot(p, p));
        p = lscl(p, 1 / r);
        if (i < k)
            d = ladd(d, lscl(p, -2 * ldot(d, p)));
    }
    lrefract(d, lscl(p, -1), n, &t);
    *exit_p = p;
    *exit_d = t;
}

static ld lmiss(ld n, int k, ld b, lv x, int *ahead)
{
    lv e, o;
    ltrace(n, k, b, &e, &o);
    lv r = ladd(x, lscl(e, -1));
    *ahead = ldot(o, r) > 0;
    return o.x * r.y - o.y * r.x;
}

enum { MAXR = 32 };

/* Reference roots (as φ) of the miss in the plane; the scan runs in b with
 * extra points toward both grazing ends. */
static int reference_roots(ld n, int k, lv x, ld *roots)
{
    enum { STEPS = 20000 };
    int count = 0;
    ld prev_b = 0, prev_h = 0;
    int have = 0;
    for (int i = 0; i <= STEPS; i++) {
        ld u = -1 + 2 * (ld)i / STEPS;
        ld b = sinl(u * 1.5707963267948966192L); /* dense near ±1 */
        if (b <= -1 || b >= 1) {
            have = 0;
            continue;
        }
        int ahead;
        ld h = lmiss(n, k, b, x, &ahead);
        if (have && (h < 0) != (prev_h < 0)) {
            ld lo = prev_b, hi = b, hlo = prev_h;
            for (int it = 0; it < 90; it++) {
                ld mid = 0.5L * (lo + hi);
                int a2;
                ld hm = lmiss(n, k, mid, x, &a2);
                if ((hm < 0) == (hlo < 0)) {
                    lo = mid;
                    hlo = hm;
                } else {
                    hi = mid;
                }
            }
            ld bm = 0.5L * (lo + hi);
            int a3;
            lmiss(n, k, bm, x, &a3);
            if (a3 && count < MAXR)
                roots[count++] = asinl(bm);
        }
        prev_b = b;
        prev_h = h;
        have = 1;
    }
    return count;
}

static dr_vec3 v(double x, double y, double z)
{
    dr_vec3 r = {x, y, z};
    return r;
}

/* Cases: (n, k, x in the plane frame (x1 along L, x2 off axis)). */
typedef struct rcase {
    double n;
    int k;
    double x1, x2;
} rcase;

static void test_roots(void)
{
    static const rcase cases[] = {
        {1.33, 0, 3.0, 0.3},  {1.33, 0, 2.2, 0.05}, {1.33, 0, 1.5, 0.9},  {1.33, 0, 10.0, 2.0},
        {1.33, 0, 0.2, 1.05}, {1.5, 0, 2.0, 0.1},   {2.0, 0, 1.2, 0.2},   {3.5, 0, 0.5, 1.2},
        {1.0001, 0, 4.0, 0.5},{1.33, 1, -3.0, 1.5}, {1.33, 1, -2.0, 0.4}, {1.33, 1, 0.5, 1.3},
        {1.5, 1, -5.0, 4.0},  {1.33, 2, 0.0, 3.0},  {1.33, 2, 2.0, 1.5},  {1.33, 3, -1.0, 2.0},
        {1.7, 2, 3.0, 2.5},   {1.33, 0, 1e3, 30.0}, {1.33, 1, -1e3, 600.0},
        {1.33, 0, 1.4, 0.05}, {1.33, 0, 1.2, 0.15}, {1.33, 0, 1.6, 0.03}, {1.33, 0, 1.0, 0.2},
        {1.33, 1, -2.0, 1.759}, {1.33, 1, -1.4, 1.76}, {1.2, 0, 2.5, 0.04},
        {1.33, -1, -3.0, 1.0}, {1.33, -1, 2.0, 1.5},  {1.5, -1, 0.1, 1.2},
    };
    int missed = 0, spurious = 0, total = 0;
    double worst_phi = 0;
    /* The listed cases, then random ones (one seed each). */
    enum { RANDOM = 120 };
    size_t listed = sizeof cases / sizeof cases[0];
    for (size_t c = 0; c < listed + RANDOM; c++) {
        rcase random_case;
        if (c >= listed) {
            th_rng rng = th_rng_seeded(0xC0FFEE00ull + c);
            static const double ns[4] = {1.0001, 1.33, 1.5, 2.2};
            random_case.n = ns[(int)(4 * th_uniform(&rng))];
            random_case.k = (int)(4 * th_uniform(&rng)) - 1;
            do {
                random_case.x1 = -6 + 12 * th_uniform(&rng);
                random_case.x2 = 6 * th_uniform(&rng) * th_uniform(&rng) + 1e-3;
            } while (random_case.x1 * random_case.x1 + random_case.x2 * random_case.x2 < 1.02);
        }
        const rcase *rc = c < listed ? &cases[c] : &random_case;
        ld ref[MAXR];
        lv x = lmk(rc->x1, rc->x2);
        int nref = reference_roots(rc->n, rc->k, x, ref);
        /* The same point in 3-D: L = unit (1, 2, 2)/3, e2 ⊥ L. */
        dr_vec3 L = v(1.0 / 3, 2.0 / 3, 2.0 / 3), e2 = v(2.0 / 3, 1.0 / 3, -2.0 / 3);
        dr_vec3 p = v(rc->x1 * L.x + rc->x2 * e2.x, rc->x1 * L.y + rc->x2 * e2.y,
                      rc->x1 * L.z + rc->x2 * e2.z);
        dr_connection_result r = dr_connect_external(rc->n, L, p, rc->k);
        total += nref;
        for (int i = 0; i < nref; i++) {
            double best = 1e9;
            for (int j = 0; j < r.count; j++)
                best = fmin(best, fabs(r.paths[j].phi - (double)ref[i]));
            /* A root at grazing entry (|φ| within 1e-6 of π/2) carries no
             * light (T = 0 there); the solver may clamp it. */
            if (best > 1e-9 && fabsl(fabsl(ref[i]) - 1.5707963267948966L) > 1e-6L) {
                missed++;
                printf("  case %zu: reference root phi=%.12Lf missed (best %.3g)\n", c, ref[i], best);
            } else if (best <= 1e-9) {
                worst_phi = fmax(worst_phi, best);
            }
        }
        for (int j = 0; j < r.count; j++) {
            double best = 1e9;
            for (int i = 0; i < nref; i++)
                best = fmin(best, fabs(r.paths[j].phi - (double)ref[i]));
            if (best > 1e-9 && fabs(fabs(r.paths[j].phi) - 1.5707963267948966) > 1e-6) {
                spurious++;
                printf("  case %zu: spurious path phi=%.12f\n", c, r.paths[j].phi);
            }
            /* Consistency: the exit line passes through the point. */
            dr_sphere_path *q = &r.paths[j];
            dr_vec3 rr = v(p.x - q->exit_point.x, p.y - q->exit_point.y, p.z - q->exit_point.z);
            double along = rr.x * q->exit_dir.x + rr.y * q->exit_dir.y + rr.z * q->exit_dir.z;
            dr_vec3 off = v(rr.x - along * q->exit_dir.x, rr.y - along * q->exit_dir.y,
                            rr.z - along * q->exit_dir.z);
            double miss = sqrt(off.x * off.x + off.y * off.y + off.z * off.z);
            th_check(miss <= 1e-11 * fmax(1.0, fabs(rc->x1) + fabs(rc->x2)),
                     "case %zu path %d: exit line misses the point by %g", c, j, miss);
            th_check(fabs(q->distance - along) <= 1e-9 * fmax(1.0, along),
                     "case %zu path %d: distance %g vs %g", c, j, q->distance, along);
        }
    }
    printf("reference paths: %d over %zu cases\n", total, listed + RANDOM);
    th_check(total >= 100, "too few reference paths (%d): the cases do not exercise the solver", total);
    th_measure_le("paths missed", missed, 0);
    th_measure_le("paths spurious", spurious, 0);
    th_measure_le("worst |phi - phi_ref|", worst_phi, 1e-9);
}

/* Fresnel s/p products against __float128. */
static quad q_rs(quad n, quad ci)
{
    quad st2 = (1 - ci * ci) / (n * n), ct = sqrtq(1 - st2);
    quad a = (ci - n * ct) / (ci + n * ct);
    return a * a;
}
static quad q_rp(quad n, quad ci)
{
    quad st2 = (1 - ci * ci) / (n * n), ct = sqrtq(1 - st2);
    quad a = (n * ci - ct) / (n * ci + ct);
    return a * a;
}

static void test_weights(void)
{
    double worst = 0;
    int checked = 0;
    dr_vec3 L = v(0, 0, 1);
    for (int k = -1; k <= 3; k++)
        for (int s = 0; s < 40; s++) {
            double x1 = -4 + 8.0 * s / 39, x2 = 0.3 + 0.1 * s;
            dr_connection_result r = dr_connect_external(1.33, L, v(x2, 0, x1), k);
            for (int j = 0; j < r.count; j++) {
                quad ci = cosq((quad)r.paths[j].phi);
                quad rs = q_rs((quad)1.33, ci), rp = q_rp((quad)1.33, ci);
                quad ws = (1 - rs) * (1 - rs) * powq(rs, k), wp = (1 - rp) * (1 - rp) * powq(rp, k);
                quad w = (1 - (rs + rp) / 2) * (1 - (rs + rp) / 2) * powq((rs + rp) / 2, k);
                if (k < 0) {
                    ws = rs;
                    wp = rp;
                    w = (rs + rp) / 2;
                }
                worst = fmax(worst, fabs(r.paths[j].ws - (double)ws));
                worst = fmax(worst, fabs(r.paths[j].wp - (double)wp));
                worst = fmax(worst, fabs(r.paths[j].w - (double)w));
                checked++;
            }
        }
    th_check(checked > 50, "weights: only %d paths", checked);
    th_measure_le("Fresnel products Ts^2 Rs^k, Tp^2 Rp^k, T^2 R^k vs __float128", worst, 1e-14);
}

/* 3-D ray count. */
typedef struct d3 {
    double x, y, z;
} d3;
static d3 dmk(double x, double y, double z) { d3 r = {x, y, z}; return r; }
static double ddot(d3 a, d3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
static d3 dadd(d3 a, d3 b) { return dmk(a.x + b.x, a.y + b.y, a.z + b.z); }
static d3 dscl(d3 a, double s) { return dmk(a.x * s, a.y * s, a.z * s); }
static int drefract(d3 d, d3 nrm, double eta, d3 *out)
{
    double ci = -ddot(d, nrm), s2 = eta * eta * (1 - ci * ci);
    if (s2 > 1)
        return 0;
    *out = dadd(dscl(d, eta), dscl(nrm, eta * ci - sqrt(1 - s2)));
    return 1;
}

static void test_density(void)
{
    typedef struct dcase {
        double n;
        int k;
        d3 x;
        double eps;
    } dcase;
    static const dcase cases[] = {
        {1.33, 0, {0.35, 0.1, 3.0}, 0.02},  /* one path, behind the droplet */
        {1.33, 0, {0.12, 0.0, 1.4}, 0.004},  /* inside the caustic: three paths */
        {1.33, 1, {1.759, 0.0, -2.0}, 0.02}, /* two rainbow paths */
        {1.5, 0, {0.8, 0.3, 1.6}, 0.02},
        {1.33, 1, {1.6, 0.9, -3.0}, 0.02},
        {1.33, -1, {1.5, 0.4, -2.0}, 0.02}, /* the light reflected off the outside */  /* toward the rainbow, in front */
        /* Higher orders and indices, at points placed on a traced ray
         * (E + s o of the entry angle φ0, turned 0.7 rad about L):
         * (n, k, φ0, s) = (2.5, 2, 0.6, 3), (4, 1, 0.9, 2), (1.5, 3, 0.4, 4),
         * (1.33, 5, 1.0, 2), (1.33, 7, 1.2, 3), and 1.33, 1, 0.5 at s = 30 (a
         * farther point: ε grows with it). */
        {2.5, 2, {0.912011, 0.768176, 3.678336}, 0.02},
        {4.0, 1, {1.381830, 1.163899, -2.054829}, 0.02},
        {1.5, 3, {-3.707040, -3.122397, -0.936473}, 0.02},
        {1.33, 5, {-0.519991, -0.437983, -2.588241}, 0.02},
        {1.33, 7, {2.038870, 1.717316, 2.251217}, 0.03},
        {1.33, 1, {-11.128653, -9.373535, -27.238665}, 0.3},
    };
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        const dcase *dc = &cases[c];
        const double eps = dc->eps;
        dr_connection_result r = dr_connect_external(dc->n, v(0, 0, 1), v(dc->x.x, dc->x.y, dc->x.z), dc->k);
        double want = 0;
        for (int j = 0; j < r.count; j++)
            want += r.paths[j].jacobian;
        /* Jittered grid over the disk: only rays whose exit line passes within
         * eps of the point count. */
        const int grid = 3000;
        const double cell = 2.0 / grid;
        th_rng rng = th_rng_seeded(1000 + c);
        long hits = 0;
        for (int gi = 0; gi < grid; gi++)
            for (int gj = 0; gj < grid; gj++) {
                double bx = -1 + (gi + th_uniform(&rng)) * cell;
                double by = -1 + (gj + th_uniform(&rng)) * cell;
                double b2 = bx * bx + by * by;
                if (b2 >= 1)
                    continue;
                d3 p = dmk(bx, by, -sqrt(1 - b2)), d = dmk(0, 0, 1), t;
                if (dc->k < 0) {
                    t = dadd(d, dscl(p, -2 * ddot(d, p)));
                    d3 rel = dadd(dc->x, dscl(p, -1));
                    double along = ddot(rel, t);
                    if (along <= 0)
                        continue;
                    d3 off = dadd(rel, dscl(t, -along));
                    hits += ddot(off, off) < eps * eps;
                    continue;
                }
                drefract(d, p, 1 / dc->n, &t);
                d = t;
                for (int i = 0; i <= dc->k; i++) {
                    p = dadd(p, dscl(d, -2 * ddot(p, d)));
                    p = dscl(p, 1 / sqrt(ddot(p, p)));
                    if (i < dc->k)
                        d = dadd(d, dscl(p, -2 * ddot(d, p)));
                }
                if (!drefract(d, dscl(p, -1), dc->n, &t))
                    continue;
                d3 rel = dadd(dc->x, dscl(p, -1));
                double along = ddot(rel, t);
                if (along <= 0)
                    continue;
                d3 off = dadd(rel, dscl(t, -along));
                if (ddot(off, off) < eps * eps)
                    hits++;
            }
        double got = hits * cell * cell / (3.14159265358979 * eps * eps);
        /* Counting noise (≈ Poisson for a jittered grid, an upper bound) and
         * the variation of the density over the ε-disk (second order: a few
         * percent at ε = 0.02 away from the caustic). */
        double sigma = sqrt((double)hits + 1.0) * cell * cell / (3.14159265358979 * eps * eps);
        double bound = 4 * sigma + 0.05 * want;
        char name[96];
        snprintf(name, sizeof name, "density case %zu (%d paths): |count - sum J| (sum J %.4g)", c,
                 r.count, want);
        th_measure_le(name, fabs(got - want), bound);
    }
}

static void test_entry_limit(void)
{
    /* A point just outside the sphere at normal m: order-0 light reaching it
     * leaves the sphere near m; its entry points are the entry solve's. */
    double worst = 0;
    int matched = 0, expected = 0;
    dr_vec3 L = v(0, 0, 1);
    for (int i = 0; i < 24; i++) {
        double xi = (60.0 + 1.2 * i) * 3.14159265358979 / 180; /* sin ξ = (L, m) > 0 */
        dr_vec3 m = v(cos(xi), 0, sin(xi));
        dr_entry_result e = dr_entry_solve(1.33, L, m, DR_ENTRY_EXACT);
        double lift = 1.0 + 1e-9;
        dr_connection_result r = dr_connect_external(1.33, L, v(m.x * lift, 0, m.z * lift), 0);
        for (int a = 0; a < e.count; a++) {
            if (e.paths[a].transmission < 1e-6)
                continue; /* grazing entry: no light */
            expected++;
            double best = 1e9;
            for (int j = 0; j < r.count; j++) {
                dr_vec3 d = v(r.paths[j].entry_point.x - e.paths[a].entry_normal.x,
                              r.paths[j].entry_point.y - e.paths[a].entry_normal.y,
                              r.paths[j].entry_point.z - e.paths[a].entry_normal.z);
                best = fmin(best, sqrt(d.x * d.x + d.y * d.y + d.z * d.z));
            }
            if (best < 1e-5)
                matched++;
            worst = fmax(worst, best);
        }
    }
    th_check(expected > 20, "entry limit: only %d entry-solve paths", expected);
    th_measure_le("entry-solve paths without an order-0 connection", expected - matched, 0);
    th_measure_le("worst |entry point - entry normal| (point 1e-9 off the surface)", worst, 1e-5);
}

int main(void)
{
    test_roots();
    test_weights();
    test_density();
    test_entry_limit();
    return th_finish("optics_connection");
}
