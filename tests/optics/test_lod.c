/* test_lod.c — dr_lod_compute and the ring helpers against geometry.
 *
 * The reference is the derivation of method §3 redone by measurement: a
 * circle of radius R in the plane perpendicular to the view axis at depth d
 * projects (the projection at constant depth is affine) to pixels as
 *   X = (sx x / d + 1) w / 2,  Y = (sy y / d + 1) h / 2      (d = 1 for ortho)
 * i.e. an ellipse with semi-axes R sx w / (2d), R sy h / (2d). A polygon with
 * vertices on the circle projects to a polygon with vertices on the ellipse;
 * its deviation from the ellipse is measured by dense sampling of every arc
 * against its chord. The outer-ring sector of a quad tessellation is found by
 * brute force: all vertices of the square's boundary, their angles, sorted,
 * the largest gap. Nothing is shared with src/optics. (Its refusal of
 * inputs outside the domain: test_lod_invalid.c.)
 */
#include <float.h>
#include <math.h>
#include "quad_ref.h"
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dropref/dr_optics.h"
#include "harness.h"

__extension__ typedef __float128 quad;

static const double eps = DBL_EPSILON;
static const double two_pi = 6.283185307179586476925286766559;

enum { LMAX = 100000 };

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Angles of the outer ring of an L×L quad tessellation mapped radially to the
 * circle: every boundary vertex (u' or v' = ±1, the other −1 + 2k/L). Sorted,
 * into angles[0 .. 4(L+1)−1]; returns the count. */
static size_t ring_angles(int L, double *angles)
{
    size_t c = 0;
    for (int k = 0; k <= L; k++) {
        double t = -1.0 + 2.0 * k / L;
        angles[c++] = atan2(t, 1.0);
        angles[c++] = atan2(t, -1.0);
        angles[c++] = atan2(1.0, t);
        angles[c++] = atan2(-1.0, t);
    }
    qsort(angles, c, sizeof *angles, cmp_double);
    return c;
}

static double brute_ring_max_sector(int L, double *scratch)
{
    size_t c = ring_angles(L, scratch);
    double gap = scratch[0] + two_pi - scratch[c - 1];
    for (size_t i = 1; i < c; i++)
        if (scratch[i] - scratch[i - 1] > gap)
            gap = scratch[i] - scratch[i - 1];
    return gap;
}

/* ---- pixel geometry ---- */

typedef struct ellipse {
    double cx, cy, ax, by; /* centre and semi-axes in pixels */
} ellipse;

static void ell_point(const ellipse *e, double th, double *x, double *y)
{
    *x = e->cx + e->ax * cos(th);
    *y = e->cy + e->by * sin(th);
}

static double seg_dist(double px, double py, double ax, double ay, double bx, double by)
{
    double dx = bx - ax, dy = by - ay;
    double l2 = dx * dx + dy * dy;
    double t = l2 > 0 ? ((px - ax) * dx + (py - ay) * dy) / l2 : 0;
    if (t < 0) t = 0;
    if (t > 1) t = 1;
    double qx = ax + t * dx - px, qy = ay + t * dy - py;
    return sqrt(qx * qx + qy * qy);
}

/* Largest distance from the ellipse to the inscribed polygon with vertices at
 * the (sorted, in [θ0, θ0 + 2π)) angles; every arc sampled at 17 points
 * against its own chord (the sample set includes the arc's middle, where the
 * distance of an affine image of a circle arc to its chord peaks). */
static double polygon_deviation(const ellipse *e, const double *th, size_t count)
{
    enum { J = 16 };
    double worst = 0;
    for (size_t i = 0; i < count; i++) {
        double a = th[i], b = (i + 1 < count) ? th[i + 1] : th[0] + two_pi;
        double ax, ay, bx, by;
        ell_point(e, a, &ax, &ay);
        ell_point(e, b, &bx, &by);
        for (int j = 1; j < J; j++) {
            double px, py;
            ell_point(e, a + (b - a) * j / J, &px, &py);
            double dd = seg_dist(px, py, ax, ay, bx, by);
            if (dd > worst)
                worst = dd;
        }
    }
    return worst;
}

/* ---- reference formula in quad ---- */

typedef struct ref_lod {
    quad x;        /* 2 Δp d / (R S M) */
    quad alpha;    /* 2 acos(1 − x), 2π when 1 − x ≤ −1 */
    quad q;        /* 2π / α */
    quad diameter; /* R S M / d, pixels */
    double alpha_err; /* allowed |Δα| of a double evaluation */
} ref_lod;

static ref_lod ref_formula(const dr_lod_desc *d)
{
    ref_lod r;
    quad S = d->sx > d->sy ? d->sx : d->sy;
    quad M = d->width > d->height ? d->width : d->height;
    quad dist = d->ortho ? 1 : d->distance;
    quad pi = acosq(-1);
    r.x = 2 * (quad)d->dp * dist / ((quad)d->radius * S * M);
    r.diameter = (quad)d->radius * S * M / dist;
    quad arg = 1 - r.x;
    r.alpha = arg <= -1 ? 2 * pi : 2 * acosq(arg);
    r.q = 2 * pi / r.alpha;
    /* double: x carries ~4 roundings (≤ 2 eps x), 1 − x one more (≤ eps/2):
     * Δarg ≤ 2 eps (x + 1). acos moves by ≤ Δarg / sqrt(1 − arg²), and near
     * arg = ±1 by ≤ sqrt(2 Δarg) (acos(1 − y) ≈ sqrt(2y)); α = 2 acos doubles
     * either; take the smaller valid bound, with a factor 2 of margin on the
     * sqrt form; plus acos's own rounding (4 eps relative). */
    double a = (double)arg;
    double s = 1 - a * a;
    double darg = 2 * eps * ((double)r.x + 1);
    double b_lin = s > 0 ? 2 * darg / sqrt(s) : HUGE_VAL;
    double b_sqrt = 4 * sqrt(2 * darg);
    r.alpha_err = b_lin < b_sqrt ? b_lin : b_sqrt;
    r.alpha_err += 4 * eps * (double)r.alpha;
    return r;
}

/* The smallest level ≥ 1 whose ring sector is ≤ alpha, by scanning g[1..]. */
static int scan_level(const double *g, double alpha)
{
    for (int L = 1; L <= LMAX; L++)
        if (g[L] <= alpha)
            return L;
    return -1;
}

static double log_uniform(th_rng *r, double lo, double hi)
{
    return lo * pow(hi / lo, th_uniform(r));
}

int main(void)
{
    double *g = malloc((LMAX + 1) * sizeof *g);
    double *scratch = malloc((4 * (size_t)LMAX + 8) * sizeof *scratch);
    double *poly = malloc((4 * (size_t)LMAX + 8) * sizeof *poly);
    if (!g || !scratch || !poly)
        return EXIT_FAILURE;

    /* ---- dr_lod_ring_max_sector against brute force ---- */
    {
        double worst = 0;
        int worst_L = 0;
        for (int L = 1; L <= 1000; L++) {
            double e = fabs(dr_lod_ring_max_sector(L) - brute_ring_max_sector(L, scratch));
            if (!(e <= worst)) {
                worst = e;
                worst_L = L;
            }
        }
        for (int i = 0; i < 40; i++) {
            th_rng rng = th_rng_seeded(424242ull + (unsigned long long)i);
            int L = 1000 + (int)(th_uniform(&rng) * (LMAX - 1000));
            if (i == 0)
                L = LMAX;
            double e = fabs(dr_lod_ring_max_sector(L) - brute_ring_max_sector(L, scratch));
            if (!(e <= worst)) {
                worst = e;
                worst_L = L;
            }
        }
        printf("ring sector: L=1 %.17g (π/2 = %.17g), worst at L=%d\n",
               dr_lod_ring_max_sector(1), two_pi / 4, worst_L);
        /* brute-force angles are atan2 of exact-ish points: ≤ 2 ulp of π each */
        th_measure_le("ring_max_sector vs brute force (L<=1000, 40 random L<=1e5)", worst, 1e-14);
    }
    for (int L = 1; L <= LMAX; L++)
        g[L] = dr_lod_ring_max_sector(L);

    /* ---- dr_lod_bound_keeping_level against the scan ---- */
    {
        int mism = 0;
        long tried = 0;
        for (int L = 1; L <= 3000; L++) {
            double a1 = g[L], a0 = nextafter(g[L], 0.0);
            int s1 = scan_level(g, a1), s0 = scan_level(g, a0);
            int i1 = dr_lod_bound_keeping_level(a1), i0 = dr_lod_bound_keeping_level(a0);
            tried += 2;
            if (i1 != s1 || i0 != s0) {
                if (mism++ < 5)
                    th_check(0, "bound_keeping_level: alpha=g[%d]: impl %d scan %d; "
                                "alpha just below: impl %d scan %d", L, i1, s1, i0, s0);
            }
        }
        for (int i = 0; i < 4000; i++) {
            unsigned long long seed = 31337000ull + (unsigned long long)i;
            th_rng rng = th_rng_seeded(seed);
            double a = log_uniform(&rng, g[LMAX], two_pi);
            int s = scan_level(g, a), im = dr_lod_bound_keeping_level(a);
            tried++;
            if (s != im && mism++ < 10)
                th_check(0, "bound_keeping_level(%.17g) = %d, scan %d (seed %llu)", a, im, s,
                         seed);
        }
        th_check(dr_lod_bound_keeping_level(two_pi) == 1, "bound_keeping_level(2π) != 1");
        th_check(dr_lod_bound_keeping_level(g[1]) == 1, "bound_keeping_level(π/2) != 1");
        printf("bound_keeping_level: %ld alphas, %d mismatches\n", tried, mism);
        th_measure_le("bound_keeping_level mismatches vs scan L=1..1e5", mism, 0);
    }

    /* ---- dr_lod_compute on random spheres and projections ---- */
    long cases = 0, below = 0, below_amb = 0, boundary = 0, geo = 0, rim_geo = 0;
    long paper_exceed = 0, nm1_checked = 0, skipped_big = 0, capped = 0;
    double max_dev = 0, max_bound = 0, max_alpha_ratio = 0, max_rim_dev = 0;
    double max_dev_tol = 0, max_rim_tol = 0;
    double max_paper_dev = 0, min_nm1_bound = HUGE_VAL, max_nm1_ratio_fail = 0;
    for (int i = 0; i < 6000; i++) {
        unsigned long long seed = 555000000ull + (unsigned long long)i;
        th_rng rng = th_rng_seeded(seed);
        dr_lod_desc d;
        memset(&d, 0, sizeof d);
        d.ortho = th_uniform(&rng) < 0.3;
        d.radius = log_uniform(&rng, 1e-3, 1e2);
        d.width = (int)log_uniform(&rng, 1, 4097);
        d.height = (int)log_uniform(&rng, 1, 4097);
        d.dp = log_uniform(&rng, 0.01, 10);
        if (d.ortho) {
            d.sx = log_uniform(&rng, 1e-4, 10) / d.radius;
            d.sy = log_uniform(&rng, 1e-4, 10) / d.radius;
            d.distance = th_uniform(&rng) < 0.5 ? 0 : log_uniform(&rng, 1e-3, 1e3);
        } else {
            d.sx = log_uniform(&rng, 0.3, 5);
            d.sy = th_uniform(&rng) < 0.3 ? d.sx * d.width / d.height
                                          : log_uniform(&rng, 0.3, 5);
            d.distance = d.radius * (1.01 + log_uniform(&rng, 1e-2, 1e4));
        }
        if (i % 10 == 9) {
            /* put 2π/α on an integer k: Δp = R S M (1 − cos(π/k)) / (2d) */
            int k = 3 + (int)(th_uniform(&rng) * 2000);
            quad S = d.sx > d.sy ? d.sx : d.sy;
            quad M = d.width > d.height ? d.width : d.height;
            quad dist = d.ortho ? 1 : d.distance;
            double dpk = (double)((quad)d.radius * S * M * (1 - cosq(acosq(-1) / k)) /
                                  (2 * dist));
            if (dpk >= 1e-3) /* keep pixel rounding small against Δp */
                d.dp = dpk;
        }
        double u = th_uniform(&rng);
        d.cap = u < 0.4 ? 0 : u < 0.7 ? 64 : 1 + (int)(th_uniform(&rng) * 200);
        double cx = th_uniform(&rng) * d.width, cy = th_uniform(&rng) * d.height;
        double phase = two_pi * th_uniform(&rng);

        dr_lod out;
        dr_error err;
        memset(&err, 0, sizeof err);
        memset(&out, 0, sizeof out);
        dr_status st = dr_lod_compute(&d, &out, &err);
        cases++;
        if (!th_check(st == DR_OK, "seed %llu: status %d (%s)", seed, (int)st, err.message))
            continue;
        ref_lod ref = ref_formula(&d);
        int fails_before = th_failures;

        /* below tolerance exactly when the projected diameter ≤ Δp */
        double diam = (double)ref.diameter;
        if (fabs(diam - d.dp) <= 1e-12 * d.dp) {
            below_amb++;
        } else {
            int want = diam < d.dp;
            th_check(out.below_tolerance == want,
                     "seed %llu: below_tolerance %d, projected diameter %.17g vs dp %.17g", seed,
                     out.below_tolerance, diam, d.dp);
        }
        if (out.below_tolerance) {
            below++;
            th_check(out.sectors == 1 && fabs(out.alpha - two_pi) <= 2 * eps * two_pi,
                     "seed %llu: below tolerance but sectors %d alpha %.17g", seed, out.sectors,
                     out.alpha);
        }

        /* α against the quad formula, within its conditioned error */
        double ea = fabs((double)((quad)out.alpha - ref.alpha));
        if (ea / ref.alpha_err > max_alpha_ratio)
            max_alpha_ratio = ea / ref.alpha_err;
        th_check(ea <= ref.alpha_err, "seed %llu: alpha %.17g vs ref %.17g (allowed %.3g)", seed,
                 out.alpha, (double)ref.alpha, ref.alpha_err);

        /* N = ceil(2π/α), except where 2π/α is within the α error of an
         * integer (then either neighbour is honest) */
        double q = (double)ref.q;
        double qerr = q * (ref.alpha_err / (double)ref.alpha) + 4 * eps * q;
        /* (α = 2π exactly, below tolerance, gives q = 1 with no ambiguity) */
        int at_boundary = ref.alpha < 2 * acosq(-1) && fabs(q - nearbyint(q)) <= qerr;
        if (at_boundary)
            boundary++;
        int nref = (int)ceilq(ref.q);
        if (nref < 1)
            nref = 1;
        if (at_boundary)
            th_check(out.sectors >= (int)ceil(q - qerr) && out.sectors <= (int)ceil(q + qerr),
                     "seed %llu: sectors %d, 2π/α = %.17g ± %.3g (boundary)", seed, out.sectors,
                     q, qerr);
        else
            th_check(out.sectors == nref, "seed %llu: sectors %d, want ceil(%.17g) = %d", seed,
                     out.sectors, q, nref);
        th_check(out.sectors >= 1, "sectors < 1");

        /* the levels, from the reference: the paper's level is the fewest
         * segments per edge whose four edges hold N_ref sectors; the
         * bound-keeping level is the first ring whose widest sector fits the
         * reference α (a scan of the ring table), unless α_ref lies within
         * its error of a ring's sector (then either neighbour is honest). */
        if (!at_boundary) {
            int paper_ref = 1;
            while (4 * paper_ref < nref)
                paper_ref++;
            th_check(out.paper_level == paper_ref, "seed %llu: paper_level %d, reference %d",
                     seed, out.paper_level, paper_ref);
        }
        int edge_ref = scan_level(g, (double)ref.alpha);
        int edge_ambiguous =
            edge_ref > 0 && (fabs(g[edge_ref] - (double)ref.alpha) <= 2 * ref.alpha_err ||
                             (edge_ref > 1 && fabs(g[edge_ref - 1] - (double)ref.alpha) <=
                                                  2 * ref.alpha_err));
        if (edge_ref > 0 && !edge_ambiguous)
            th_check(out.edge_level == edge_ref, "seed %llu: edge_level %d, reference scan %d",
                     seed, out.edge_level, edge_ref);
        int want_level = d.cap > 0 && out.edge_level > d.cap ? d.cap : out.edge_level;
        th_check(out.level == want_level, "seed %llu: level %d, want %d (edge %d cap %d)", seed,
                 out.level, want_level, out.edge_level, d.cap);
        th_check(out.bound_holds == (d.cap == 0 || out.edge_level <= d.cap),
                 "seed %llu: bound_holds %d (edge %d cap %d)", seed, out.bound_holds,
                 out.edge_level, d.cap);
        if (!out.bound_holds)
            capped++;

        /* geometry: the projected N-gon stays within Δp of the projected circle */
        double dist = d.ortho ? 1.0 : d.distance;
        ellipse e = {cx, cy, d.radius * d.sx * d.width / (2 * dist),
                     d.radius * d.sy * d.height / (2 * dist)};
        double S = d.sx > d.sy ? d.sx : d.sy;
        double M = d.width > d.height ? d.width : d.height;
        /* rounding of pixel coordinates (~|X| eps per op) and the α error's
         * effect on the deviation (relative 2 Δα/α) */
        double tol = d.dp * 2 * (ref.alpha_err / (double)ref.alpha) +
                     64 * eps * (fabs(cx) + fabs(cy) + e.ax + e.by) + 1e-12 * d.dp;
        int N = out.sectors;
        if (N <= 20000) {
            for (int k = 0; k < N; k++)
                poly[k] = phase + two_pi * k / N;
            double dev = polygon_deviation(&e, poly, (size_t)N);
            double bound = (double)((quad)d.radius *
                                    (1 - cosq(acosq(-1) / N)) * S * M / (2 * (quad)dist));
            if (N == 1)
                bound = diam; /* a single vertex: the whole diameter */
            geo++;
            if (dev / d.dp > max_dev)
                max_dev = dev / d.dp;
            if (dev / (d.dp + tol) > max_dev_tol)
                max_dev_tol = dev / (d.dp + tol);
            if (bound / d.dp > max_bound)
                max_bound = bound / d.dp;
            th_check(dev <= d.dp + tol, "seed %llu: N=%d deviation %.17g px > dp %.17g", seed, N,
                     dev, d.dp);
            /* N − 1 sectors break the bound */
            if (N - 1 >= 3) {
                quad b1 = (quad)d.radius * (1 - cosq(acosq(-1) / (N - 1))) * S * M /
                          (2 * (quad)dist);
                double r1 = (double)(b1 / (quad)d.dp);
                nm1_checked++;
                if (r1 < min_nm1_bound)
                    min_nm1_bound = r1;
                if (!at_boundary) {
                    if (r1 <= 1 && 1 - r1 > max_nm1_ratio_fail)
                        max_nm1_ratio_fail = 1 - r1;
                    th_check(r1 > 1, "seed %llu: N-1=%d sectors already satisfy the bound "
                                     "(bound/dp = %.17g)", seed, N - 1, r1);
                }
            }
        } else {
            skipped_big++;
        }

        /* the real rim of the quad tessellation: at edge_level within Δp, at
         * paper_level possibly not */
        if (out.edge_level <= 10000) {
            int L = out.edge_level;
            size_t c = ring_angles(L, poly);
            for (size_t k = 0; k < c; k++)
                poly[k] += phase;
            double dev = polygon_deviation(&e, poly, c);
            rim_geo++;
            if (dev / d.dp > max_rim_dev)
                max_rim_dev = dev / d.dp;
            if (dev / (d.dp + tol) > max_rim_tol)
                max_rim_tol = dev / (d.dp + tol);
            th_check(dev <= d.dp + tol, "seed %llu: rim at edge_level %d deviates %.17g px > "
                                        "dp %.17g", seed, L, dev, d.dp);
            int P = out.paper_level;
            c = ring_angles(P, poly);
            for (size_t k = 0; k < c; k++)
                poly[k] += phase;
            double devp = polygon_deviation(&e, poly, c);
            if (devp / d.dp > max_paper_dev)
                max_paper_dev = devp / d.dp;
            if (devp > d.dp + tol)
                paper_exceed++;
        }
        if (th_failures != fails_before)
            printf("  (seed %llu: R=%.17g d=%.17g w=%d h=%d sx=%.17g sy=%.17g dp=%.17g ortho=%d "
                   "cap=%d)\n", seed, d.radius, d.distance, d.width, d.height, d.sx, d.sy, d.dp,
                   d.ortho, d.cap);
    }
    printf("lod: %ld cases (%ld below tolerance, %ld within 1e-12 of the tolerance diameter, "
           "%ld past the cap)\n", cases, below, below_amb, capped);
    printf("lod: %ld polygon checks (%ld skipped with N > 20000), %ld rim checks\n", geo,
           skipped_big, rim_geo);
    printf("lod: %ld cases with 2π/α within rounding of an integer (N ambiguous)\n", boundary);
    th_check(below > 100 && geo > 1000 && rim_geo > 1000, "too few cases of some kind");
    th_measure_le("lod: max |alpha - ref| / conditioned bound", max_alpha_ratio, 1.0);
    printf("lod: max bound(N)/dp = %.6g (the formula's bound at N sectors)\n", max_bound);
    printf("lod: max pixel deviation(N-gon) / dp = %.12g\n", max_dev);
    /* tol: pixel rounding (64 eps · coordinate size) and the α error's effect */
    th_measure_le("lod: max pixel deviation(N-gon) / (dp + tol)", max_dev_tol, 1.0);
    printf("lod: N-1 sectors checked in %ld cases; smallest bound(N-1)/dp = %.9g\n",
           nm1_checked, min_nm1_bound);
    th_measure_le("lod: N-1 satisfying the bound (max 1 - bound/dp, off-boundary)",
                  max_nm1_ratio_fail, 0.0);
    printf("lod: max rim deviation at edge_level / dp = %.12g\n", max_rim_dev);
    th_measure_le("lod: max rim deviation at edge_level / (dp + tol)", max_rim_tol, 1.0);
    printf("lod: rim at paper_level exceeds dp in %ld of %ld cases (max deviation/dp %.4g) — "
           "the paper's N/4 per edge does not keep the bound\n", paper_exceed, rim_geo,
           max_paper_dev);
    th_check(paper_exceed > 0, "expected the paper level to miss the bound somewhere");

    free(g);
    free(scratch);
    free(poly);
    return th_finish("test_lod");
}
