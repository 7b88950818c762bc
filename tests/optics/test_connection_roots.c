/* test_connection_roots.c — the property test of the analytic brackets
 * (docs/model.md §13): dr_connect_external and dr_connect_direction against
 * the dense-scan reference of connection_ref.h (long double ray traces, no
 * path map), for n ∈ {1.0001, 1.33, 1.5, 2, 2.5, 4}, every order −1 … 7,
 * points from 1.0001 to 10⁶ radii at all angles, near the axis, near the
 * caustics (the folds of G, found in long double from the traced rays) and
 * near the axial foci, and directions at all angles and near the rainbows.
 *
 * Every reference root must be found (within a tolerance derived from its
 * conditioning) and no other returned, none excused; each path's density is
 * compared with the reference's |sin φ| cos φ / (x2 |dh/dφ|) (direction:
 * sin Θ for x2). The roots within reach of a fold (|G'| < NEAR_FOLD on the
 * reference's traced rays, a pair closer than ~1e-4) are counted apart, to
 * show that the cases reach the caustics. Each case draws from its own
 * seed, printed when it fails.
 */
#include <float.h>
#include <math.h>
#include <stdio.h>

#include "connection_ref.h"
#include "dropref/dr_optics.h"
#include "harness.h"

#define NEAR_FOLD 1e-4

static const double ns[6] = {1.0001, 1.33, 1.5, 2.0, 2.5, 4.0};

typedef struct counts {
    long reference, matched, missed, spurious, near_fold, cases;
    double worst_phi_ratio, worst_density_ratio;
} counts;

static counts by_order[9], totals;

static dr_vec3 v3m(double x, double y, double z)
{
    dr_vec3 r = {x, y, z};
    return r;
}

static dr_vec3 random_unit(th_rng *r)
{
    double z = 2 * th_uniform(r) - 1, az = 6.283185307179586 * th_uniform(r);
    double s = sqrt(fmax(0.0, 1 - z * z));
    return v3m(s * cos(az), s * sin(az), z);
}

/* A unit vector perpendicular to u. */
static dr_vec3 random_perp(th_rng *r, dr_vec3 u)
{
    for (;;) {
        dr_vec3 v = random_unit(r);
        double d = v.x * u.x + v.y * u.y + v.z * u.z;
        dr_vec3 p = v3m(v.x - d * u.x, v.y - d * u.y, v.z - d * u.z);
        double l = sqrt(p.x * p.x + p.y * p.y + p.z * p.z);
        if (l > 0.1)
            return v3m(p.x / l, p.y / l, p.z / l);
    }
}

/* |G'| of the reference at φ: |dh/dφ| / sqrt(d² − sin² φ) for a point,
 * |dh/dφ| for a direction. */
static ld ref_g_slope(const ref_target *t, ld d, ld phi, ld slope)
{
    if (t->direction)
        return fabsl(slope);
    ld s = sinl(phi);
    return fabsl(slope) / sqrtl((d - s) * (d + s));
}

/* One (n, order, target) case: returns the number of failures. */
static int check_case(unsigned long long seed, double n, int k, dr_vec3 L, dr_vec3 e2, double d,
                      double psi, int direction)
{
    /* The point (or direction) in 3-D, and its exact plane coordinates. */
    double c = cos(psi), s = sin(psi);
    dr_vec3 p = v3m(d * (c * L.x + s * e2.x), d * (c * L.y + s * e2.y), d * (c * L.z + s * e2.z));
    ld x1 = (ld)p.x * L.x + (ld)p.y * L.y + (ld)p.z * L.z;
    ld px = p.x - x1 * L.x, py = p.y - x1 * L.y, pz = p.z - x1 * L.z;
    ld x2 = sqrtl(px * px + py * py + pz * pz);
    ld dl = sqrtl(x1 * x1 + x2 * x2);
    ref_target t = {direction, direction ? x1 / dl : x1, direction ? x2 / dl : x2};
    ref_root ref[REF_MAX_ROOTS];
    int nref = ref_roots(n, k, &t, ref, REF_MAX_ROOTS);
    dr_connection_result r = direction ? dr_connect_direction(n, L, p, k)
                                       : dr_connect_external(n, L, p, k);
    counts *o = &by_order[k + 1];
    o->cases++;
    o->reference += nref;
    int used[DR_CONNECTION_MAX_PATHS] = {0};
    int failures = 0;
    double sin_psi = (double)(x2 / dl);
    for (int i = 0; i < nref; i++) {
        ld g1 = ref_g_slope(&t, dl, ref[i].phi, ref[i].slope);
        /* The solver's φ is good to the rounding of G (a few ulp of the
         * path's (k + 3)π) over |G'|, plus the rounding of the plane frame. */
        double tol = 1e-11 + 1e-13 * (k + 3) / (double)g1;
        int best = -1;
        double best_err = 1e300;
        for (int j = 0; j < r.count; j++) {
            double e = fabs(r.paths[j].phi - (double)ref[i].phi);
            if (!used[j] && e < best_err)
                best = j, best_err = e;
        }
        if (best >= 0 && best_err <= tol) {
            used[best] = 1;
            o->matched++;
            o->near_fold += g1 < NEAR_FOLD;
            o->worst_phi_ratio = fmax(o->worst_phi_ratio, best_err / tol);
            /* Density against the traced rays' slope. */
            double want = (double)(fabsl(sinl(ref[i].phi)) * cosl(ref[i].phi) /
                                   ((direction ? sin_psi : (double)x2) * fabsl(ref[i].slope)));
            double got = r.paths[best].jacobian;
            /* The density moves with φ by (ln J)' = cot φ − tan φ − G''/G':
             * the φ tolerance times that, plus the rounding of x2. */
            ld g2 = ref_g_slope(&t, dl, ref[i].phi, ref[i].curve);
            double phi_d = fabs(r.paths[best].phi);
            double spread = 1.0 / fmax(fabs(sin(phi_d)), 1e-300) + fabs(tan(phi_d)) +
                            (double)(g2 / g1);
            double rel_tol = 1e-9 + tol * spread + 8 * DBL_EPSILON / sin_psi;
            double rel = fabs(got - want) / want;
            if (want == 0.0)
                continue; /* no light at grazing entry: the density is 0/0 there */
            o->worst_density_ratio = fmax(o->worst_density_ratio, rel / rel_tol);
            if (!(rel <= rel_tol)) {
                failures++;
                printf("  seed %llu: n=%.4f k=%d %s d=%.6g psi=%.17g: density %.12g vs "
                       "reference %.12g (rel %.3g, limit %.3g)\n",
                       seed, n, k, direction ? "direction" : "point", d, psi, got, want, rel,
                       rel_tol);
            }
        } else {
            o->missed++;
            failures++;
            printf("  seed %llu: n=%.4f k=%d %s d=%.6g psi=%.17g: reference root phi=%.15Lf "
                   "(|G'| %.3Lg) missed (nearest %.3g)\n",
                   seed, n, k, direction ? "direction" : "point", d, psi, ref[i].phi, g1,
                   best_err);
        }
    }
    for (int j = 0; j < r.count; j++) {
        if (used[j])
            continue;
        ld phi = r.paths[j].phi;
        ld g1 = ref_g_slope(&t, dl, phi, ref_slope(n, k, &t, phi));
        o->spurious++;
        failures++;
        printf("  seed %llu: n=%.4f k=%d %s d=%.6g psi=%.17g: spurious path phi=%.15f "
               "(|G'| %.3Lg)\n",
               seed, n, k, direction ? "direction" : "point", d, psi, r.paths[j].phi, g1);
    }
    return failures;
}

/* The angle of order k's fold seen from distance d (d = 0: the far
 * field): the extremum over φ ∈ (0, π/2) of the traced exit angle α(φ)
 * (plus asin(sin φ / d) for a finite d: the polar angle of the points the
 * exit line reaches at distance d), folded into [0, π]. Only places the
 * caustic cases; the roots come from the reference scan. Returns 0 when
 * there is no fold. */
static ld traced_angle(ld n, int k, ld d, ld phi)
{
    lv e, o;
    ref_trace(n, k, phi, &e, &o);
    ld a = atan2l(o.y, o.x);
    return d > 0 ? a + asinl(sinl(phi) / d) : a;
}

static int caustic_angle(ld n, int k, ld d, ld *psi)
{
    /* Scan the slope of the traced angle on (0, π/2) for a sign change. */
    enum { STEPS = 4000 };
    ld prev = 0, prev_phi = 0;
    for (int i = 1; i < STEPS; i++) {
        ld phi = REF_HALF_PI * i / STEPS, h = 1e-7L;
        /* unwrap: differences of atan2 taken modulo 2π */
        ld dg = traced_angle(n, k, d, phi + h) - traced_angle(n, k, d, phi - h);
        dg = dg - 2 * REF_PI * floorl(dg / (2 * REF_PI) + 0.5L);
        if (i > 1 && (dg < 0) != (prev < 0)) {
            ld a = prev_phi, b = phi, sa = prev;
            for (int it = 0; it < 80; it++) {
                ld m = 0.5L * (a + b);
                ld sm = traced_angle(n, k, d, m + h) - traced_angle(n, k, d, m - h);
                sm = sm - 2 * REF_PI * floorl(sm / (2 * REF_PI) + 0.5L);
                if ((sm < 0) == (sa < 0))
                    a = m, sa = sm;
                else
                    b = m;
            }
            ld g = traced_angle(n, k, d, 0.5L * (a + b));
            g = g - 2 * REF_PI * floorl(g / (2 * REF_PI));
            *psi = g > REF_PI ? 2 * REF_PI - g : g; /* the mirror branch −φ */
            return 1;
        }
        prev = dg;
        prev_phi = phi;
    }
    return 0;
}

int main(void)
{
#if LDBL_MANT_DIG < 64
    printf("long double has %d mantissa bits: no extended reference, SKIP\n", LDBL_MANT_DIG);
    return 77;
#else
    enum { RANDOM = 200, CAUSTIC = 120, FOCUS = 80 };
    int failures = 0;
    /* 1. Random points and directions, every order. */
    for (int i = 0; i < RANDOM; i++) {
        unsigned long long seed = 0x5EED0000ull + (unsigned long long)i;
        th_rng rng = th_rng_seeded(seed);
        double n = ns[(int)(6 * th_uniform(&rng))];
        dr_vec3 L = random_unit(&rng), e2 = random_perp(&rng, L);
        double d = 1.0001 * pow(1e6 / 1.0001, th_uniform(&rng));
        double psi;
        double kind = th_uniform(&rng);
        if (kind < 0.7)
            psi = acos(1 - 2 * th_uniform(&rng)); /* all angles, uniform on the sphere */
        else {
            psi = pow(10.0, -2 - 6 * th_uniform(&rng)); /* near the axis */
            if (kind < 0.85)
                psi = 3.141592653589793 - psi;
        }
        int direction = th_uniform(&rng) < 0.25;
        int f = 0;
        for (int k = -1; k <= 7; k++)
            f += check_case(seed, n, k, L, e2, d, psi, direction);
        if (f)
            printf("FAIL: random case seed %llu (%d failures)\n", seed, f);
        failures += f;
    }
    /* 2. Near the caustics: the fold of order k seen from distance d (or the
     *    rainbow of the far field), offset by 10^-1 … 10^-10 on either side. */
    for (int i = 0; i < CAUSTIC; i++) {
        unsigned long long seed = 0xCA057000ull + (unsigned long long)i;
        th_rng rng = th_rng_seeded(seed);
        double n = ns[(int)(6 * th_uniform(&rng))];
        int k = (int)(8 * th_uniform(&rng)); /* 0 … 7: orders with folds */
        int direction = th_uniform(&rng) < 0.3;
        double d = direction ? 0.0 : 1.0001 * pow(1e6 / 1.0001, th_uniform(&rng));
        ld fold;
        if (!caustic_angle(n, k, d, &fold))
            continue; /* no fold for this order and index */
        dr_vec3 L = random_unit(&rng), e2 = random_perp(&rng, L);
        double offset = pow(10.0, -1 - 9 * th_uniform(&rng)) * (th_uniform(&rng) < 0.5 ? -1 : 1);
        double psi = (double)fold + offset;
        if (!(psi > 0 && psi < 3.141592653589793))
            continue;
        int f = check_case(seed, n, k, L, e2, direction ? 1.0 : d, psi, direction);
        if (f)
            printf("FAIL: caustic case seed %llu (%d failures)\n", seed, f);
        failures += f;
    }
    /* 3. Near the axial foci (cusps): order k focuses paraxial light at
     *    d = n / (2(n − p)) on the axis when p < n < 2p (p = k + 1). */
    for (int i = 0; i < FOCUS; i++) {
        unsigned long long seed = 0xF0C05000ull + (unsigned long long)i;
        th_rng rng = th_rng_seeded(seed);
        static const struct { double n; int k; } foci[4] = {{1.33, 0}, {1.5, 0}, {2.5, 1}, {4.0, 2}};
        int which = (int)(4 * th_uniform(&rng));
        double n = foci[which].n;
        int k = foci[which].k, p = k + 1;
        double focus = n / (2 * (n - p));
        /* Off the focus by 10^-1 … 10^-6 (the extrema of G at
         * ±sqrt(2|G'(0)|/|G'''|) stay ≥ 1e-3 apart: the fine grid resolves
         * them), and close enough to the axis to fall inside the cusp, where
         * three roots lie within that distance of φ = 0. */
        double d = focus * (1 + pow(10.0, -1 - 5 * th_uniform(&rng)) * (th_uniform(&rng) < 0.5 ? -1 : 1));
        double psi = pow(10.0, -2 - 10 * th_uniform(&rng));
        if (k % 2)
            psi = 3.141592653589793 - psi; /* odd orders focus on the light's side */
        dr_vec3 L = random_unit(&rng), e2 = random_perp(&rng, L);
        int f = check_case(seed, n, k, L, e2, d, psi, 0);
        if (f)
            printf("FAIL: focus case seed %llu (%d failures)\n", seed, f);
        failures += f;
    }
    printf("| order | cases | reference roots | matched | missed | spurious | near a fold | "
           "worst |dphi|/tol | worst density err/tol |\n");
    for (int k = 0; k < 9; k++) {
        counts *o = &by_order[k];
        printf("| %d | %ld | %ld | %ld | %ld | %ld | %ld | %.3g | %.3g |\n", k - 1, o->cases,
               o->reference, o->matched, o->missed, o->spurious, o->near_fold,
               o->worst_phi_ratio, o->worst_density_ratio);
        totals.cases += o->cases;
        totals.reference += o->reference;
        totals.matched += o->matched;
        totals.missed += o->missed;
        totals.spurious += o->spurious;
        totals.near_fold += o->near_fold;
        totals.worst_phi_ratio = fmax(totals.worst_phi_ratio, o->worst_phi_ratio);
        totals.worst_density_ratio = fmax(totals.worst_density_ratio, o->worst_density_ratio);
    }
    printf("cases %ld, reference roots %ld, matched %ld (%ld near a fold)\n", totals.cases,
           totals.reference, totals.matched, totals.near_fold);
    th_check(totals.reference >= 1000, "too few reference roots (%ld)", totals.reference);
    th_measure_le("roots missed", (double)totals.missed, 0);
    th_measure_le("roots spurious", (double)totals.spurious, 0);
    th_check(totals.near_fold >= 20, "too few roots near a fold (%ld): the caustic cases miss",
             totals.near_fold);
    th_measure_le("worst |phi - phi_ref| / its tolerance", totals.worst_phi_ratio, 1);
    th_measure_le("worst density error / its tolerance", totals.worst_density_ratio, 1);
    th_measure_le("failed cases (seeds printed above)", (double)failures, 0);
    return th_finish("optics_connection_roots");
#endif
}
