/* test_hemisphere.c — the hemisphere parametrisation (method §4) against
 * its definition evaluated in __float128, the visible cap parametrisation
 * against a direct trace (the eye's ray through the quad's disk point, met
 * with the sphere in __float128), and the hemisphere frame against the
 * definition of a right-handed orthonormal basis.
 *
 * Reference map: u' = 2u − 1, v' = 2v − 1, r = max(|u'|, |v'|),
 * (x, y) = R r (u', v') / |(u', v')|, z = R sqrt(1 − r²).
 */
#include <float.h>
#include <math.h>
#include "quad_ref.h"
#include <stdio.h>

#include "dropref/dr_optics.h"
#include "harness.h"

__extension__ typedef __float128 quad;

static const double eps = DBL_EPSILON;

static quad qlen3(dr_vec3 p)
{
    quad x = p.x, y = p.y, z = p.z;
    return sqrtq(x * x + y * y + z * z);
}

typedef struct qv3 {
    quad x, y, z;
} qv3;

static qv3 ref_offset(double u, double v, double R)
{
    quad up = 2 * (quad)u - 1, vp = 2 * (quad)v - 1;
    quad au = fabsq(up), av = fabsq(vp);
    quad r = au > av ? au : av;
    quad len = sqrtq(up * up + vp * vp);
    qv3 p;
    if (len == 0) {
        p.x = p.y = 0;
    } else {
        p.x = (quad)R * r * up / len;
        p.y = (quad)R * r * vp / len;
    }
    p.z = (quad)R * sqrtq(1 - r * r);
    return p;
}

static double dist_q(dr_vec3 a, qv3 b)
{
    double dx = fabs((double)((quad)a.x - b.x)), dy = fabs((double)((quad)a.y - b.y));
    double dz = fabs((double)((quad)a.z - b.z));
    double m = dx > dy ? dx : dy;
    return m > dz ? m : dz;
}

static const double radii[] = {1e-6, 1.0, 1e4};

typedef struct stats {
    double sphere, ref, ref_ratio, rt_interior, rt_pole_zone, neg_z, rim_z, radial;
} stats;

#define UPD(m, v) do { double v_ = (v); if (v_ > (m)) (m) = v_; } while (0)

static int printed;

/* One (u, v): on the sphere, z ≥ 0, equal to the reference, radial, and the
 * inverse round-trips. */
static void check_point(double u, double v, double R, stats *s, unsigned long long seed)
{
    dr_vec3 p = dr_hemisphere_offset(u, v, R);
    qv3 ref = ref_offset(u, v, R);
    /* |p| = R: x, y carry ~3 roundings and z one sqrt of (1 − r²) with ≤ eps
     * absolute error — the error of z is ≤ R eps/(2 z/R), but it moves |p| by
     * only (z/R)·that = R eps/2: 4 eps R overall. */
    double e_sph = fabs((double)(qlen3(p) - (quad)R)) / R;
    UPD(s->sphere, e_sph);
    th_check(e_sph <= 4 * eps, "| |p| - R | / R = %.3g at u=%.17g v=%.17g R=%g (seed %llu)",
             e_sph, u, v, R, seed);
    UPD(s->neg_z, p.z < 0 ? -p.z : 0);
    th_check(p.z >= 0, "z < 0 at u=%.17g v=%.17g", u, v);
    /* against the reference: x, y ≤ 4 eps R; z ≤ R (2 eps + 2δ/(z/R + √δ)),
     * δ = 2 eps (absolute error of 1 − r² in double). */
    double zr = (double)(ref.z / (quad)R);
    double delta = 2 * eps;
    double bz = R * (2 * eps + 2 * delta / (zr + sqrt(delta)));
    double bxy = 4 * eps * R;
    double ex = fabs((double)((quad)p.x - ref.x)), ey = fabs((double)((quad)p.y - ref.y));
    double ez = fabs((double)((quad)p.z - ref.z));
    double ratio = ex / bxy;
    if (ey / bxy > ratio)
        ratio = ey / bxy;
    if (ez / bz > ratio)
        ratio = ez / bz;
    UPD(s->ref, dist_q(p, ref) / R);
    UPD(s->ref_ratio, ratio);
    if (ratio > 1 && printed++ < 10)
        th_check(0, "offset u=%.17g v=%.17g R=%g: (%.17g %.17g %.17g) vs ref (%.17g %.17g "
                    "%.17g)", u, v, R, p.x, p.y, p.z, (double)ref.x, (double)ref.y,
                 (double)ref.z);
    /* radial: (x, y) ∥ (u', v'), same direction */
    {
        double up = 2 * u - 1, vp = 2 * v - 1;
        double l = sqrt(up * up + vp * vp);
        double xy = sqrt(p.x * p.x + p.y * p.y);
        if (l > 0 && xy > 0) {
            double cr = fabs(p.x / xy * (vp / l) - p.y / xy * (up / l));
            UPD(s->radial, cr);
            th_check(p.x * up + p.y * vp >= 0, "not radial outward at u=%.17g v=%.17g", u, v);
        }
    }
    /* inverse */
    double iu = -1, iv = -1;
    dr_hemisphere_uv(p, R, &iu, &iv);
    double e = fabs(iu - u) > fabs(iv - v) ? fabs(iu - u) : fabs(iv - v);
    double up = fabs(2 * u - 1), vp = fabs(2 * v - 1);
    double rr = up > vp ? up : vp;
    if (rr >= 1e-3) {
        UPD(s->rt_interior, e);
        if (e > 1e-12 && printed++ < 10)
            th_check(0, "round trip u=%.17g v=%.17g R=%g: got (%.17g, %.17g) (seed %llu)", u,
                     v, R, iu, iv, seed);
    } else {
        UPD(s->rt_pole_zone, e);
    }
}

static quad qdot3(dr_vec3 a, dr_vec3 b)
{
    return (quad)a.x * b.x + (quad)a.y * b.y + (quad)a.z * b.z;
}

static double frame_error(dr_vec3 pole)
{
    dr_vec3 tx = {NAN, NAN, NAN}, ty = {NAN, NAN, NAN};
    dr_hemisphere_frame(pole, &tx, &ty);
    double e = 0;
    double v[6];
    v[0] = fabs((double)(qlen3(tx) - 1));
    v[1] = fabs((double)(qlen3(ty) - 1));
    v[2] = fabs((double)qdot3(tx, ty));
    v[3] = fabs((double)qdot3(tx, pole));
    v[4] = fabs((double)qdot3(ty, pole));
    /* right-handed: tx × ty = pole, computed in quad */
    quad cx = (quad)tx.y * ty.z - (quad)tx.z * ty.y;
    quad cy = (quad)tx.z * ty.x - (quad)tx.x * ty.z;
    quad cz = (quad)tx.x * ty.y - (quad)tx.y * ty.x;
    double d1 = fabs((double)(cx - pole.x)), d2 = fabs((double)(cy - pole.y));
    double d3 = fabs((double)(cz - pole.z));
    v[5] = d1 > d2 ? (d1 > d3 ? d1 : d3) : (d2 > d3 ? d2 : d3);
    for (int i = 0; i < 6; i++) {
        if (!(v[i] <= e)) /* NaN propagates as a failure */
            e = isnan(v[i]) ? HUGE_VAL : v[i];
    }
    return e;
}

static dr_vec3 unit(double x, double y, double z)
{
    double l = sqrt(x * x + y * y + z * z);
    dr_vec3 p = {x / l, y / l, z / l};
    return p;
}

/* ---- the visible cap ----------------------------------------------------- */

/* The reference of dr_cap_offset by its definition, not its closed form:
 * the eye sits on the pole axis at distance D = R/q; the disk point of
 * (u, v) is r (u', v')/|(u', v')| scaled to the outline's angular radius
 * asin q; the ray from the eye toward it meets the sphere at its front hit
 * (the discriminant in the form R² − |E − (E·d) d|², in __float128). */
static qv3 ref_cap(double u, double v, double R, double q)
{
    quad up = 2 * (quad)u - 1, vp = 2 * (quad)v - 1;
    quad au = fabsq(up), av = fabsq(vp);
    quad r = au > av ? au : av;
    quad len = sqrtq(up * up + vp * vp);
    quad qq = q, D = (quad)R / qq;
    quad tan_beta = qq / sqrtq(1 - qq * qq);
    quad ex = len == 0 ? 0 : r * tan_beta * up / len, ey = len == 0 ? 0 : r * tan_beta * vp / len;
    quad dl = sqrtq(ex * ex + ey * ey + 1);
    quad dx = ex / dl, dy = ey / dl, dz = -1 / dl;
    quad b = D * dz; /* E·d with E = (0, 0, D) */
    quad px = -b * dx, py = -b * dy, pz = D - b * dz; /* E − (E·d) d */
    quad disc = (quad)R * R - (px * px + py * py + pz * pz);
    if (disc < 0)
        disc = 0;
    quad t = -b - sqrtq(disc);
    qv3 p = {t * dx, t * dy, D + t * dz};
    return p;
}

typedef struct cap_stats {
    double sphere, ref_ratio, below_rim, rim_z, hemi_bits;
} cap_stats;

static void check_cap(double u, double v, double R, double q, cap_stats *s)
{
    dr_vec3 p = dr_cap_offset(u, v, R, q);
    double e_sph = fabs((double)(qlen3(p) - (quad)R)) / R;
    UPD(s->sphere, e_sph);
    /* Only what the eye sees: (P − C)·(E − C) ≥ R², i.e. z ≥ R q. */
    UPD(s->below_rim, (R * q - p.z) / R);
    if (q == 0) {
        dr_vec3 h = dr_hemisphere_offset(u, v, R);
        UPD(s->hemi_bits, (h.x != p.x || h.y != p.y || h.z != p.z) ? 1.0 : 0.0);
        return;
    }
    qv3 ref = ref_cap(u, v, R, q);
    /* Error budget: r and w = sqrt((1 − r)(1 + r)) carry the hemisphere's
     * error (δ/(w + √δ) for w, δ = 2 eps); z moves by at most that
     * (dz/dw = (1 − q²)/(1 + qw)² ≤ 1), the lateral part by q times it;
     * plus a few roundings of the quotients. */
    double up = 2 * u - 1, vp = 2 * v - 1;
    double r = fabs(up) > fabs(vp) ? fabs(up) : fabs(vp);
    double w = sqrt((1 - r) * (1 + r));
    double delta = 2 * eps, werr = 2 * delta / (w + sqrt(delta));
    double bxy = R * (8 * eps + q * werr), bz = R * (6 * eps + werr);
    double ex = fabs((double)((quad)p.x - ref.x)), ey = fabs((double)((quad)p.y - ref.y));
    double ez = fabs((double)((quad)p.z - ref.z));
    double ratio = fmax(fmax(ex, ey) / bxy, ez / bz);
    UPD(s->ref_ratio, ratio);
    if (ratio > 1 && printed++ < 10)
        th_check(0, "cap u=%.17g v=%.17g R=%g q=%g: (%.17g %.17g %.17g) vs trace (%.17g %.17g %.17g)", u,
                 v, R, q, p.x, p.y, p.z, (double)ref.x, (double)ref.y, (double)ref.z);
}

static void test_cap(void)
{
    static const double qs[] = {0.0, 1e-8, 1e-3, 0.05, 0.2, 0.5, 0.9, 0.999};
    for (size_t k = 0; k < sizeof qs / sizeof qs[0]; k++) {
        cap_stats s = {0};
        double q = qs[k];
        for (size_t m = 0; m < sizeof radii / sizeof radii[0]; m++) {
            double R = radii[m];
            for (int i = 0; i <= 128; i++)
                for (int j = 0; j <= 128; j++)
                    check_cap(i / 128.0, j / 128.0, R, q, &s);
            for (int i = 0; i <= 37; i++)
                for (int j = 0; j <= 37; j++)
                    check_cap(i / 37.0, j / 37.0, R, q, &s);
            /* the outer ring lies on the tangent circle z = R q */
            for (int i = 0; i <= 1024; i++) {
                double t = i / 1024.0;
                double pts[4][2] = {{0, t}, {1, t}, {t, 0}, {t, 1}};
                for (int c = 0; c < 4; c++) {
                    dr_vec3 p = dr_cap_offset(pts[c][0], pts[c][1], R, q);
                    UPD(s.rim_z, fabs(p.z - R * q) / R);
                }
            }
        }
        char name[160];
        snprintf(name, sizeof name, "cap q=%g: max | |p| - R | / R", q);
        th_measure_le(name, s.sphere, 6 * eps);
        snprintf(name, sizeof name, "cap q=%g: max depth below the tangent circle / R", q);
        th_measure_le(name, s.below_rim, 4 * eps);
        snprintf(name, sizeof name, "cap q=%g: outer ring max |z - R q| / R", q);
        th_measure_le(name, s.rim_z, 4 * eps);
        if (q == 0) {
            th_measure_le("cap q=0: points differing from the hemisphere's (bits)", s.hemi_bits, 0.0);
        } else {
            snprintf(name, sizeof name, "cap q=%g: max err / bound vs the eye's ray traced in quad", q);
            th_measure_le(name, s.ref_ratio, 1.0);
        }
    }
}

int main(void)
{
    test_cap();
    stats s = {0};
    const int G = 256; /* power of two: u = i/G and u' = 2u − 1 are exact */
    for (size_t k = 0; k < sizeof radii / sizeof radii[0]; k++) {
        double R = radii[k];
        for (int i = 0; i <= G; i++)
            for (int j = 0; j <= G; j++)
                check_point((double)i / G, (double)j / G, R, &s, 0);
        /* a non-dyadic grid too (u' inexact), as a tessellator would emit */
        for (int i = 0; i <= 97; i++)
            for (int j = 0; j <= 97; j++)
                check_point(i / 97.0, j / 97.0, R, &s, 0);
        for (int i = 0; i < 100000; i++) {
            unsigned long long seed = 1000000ull * (k + 1) + (unsigned long long)i;
            th_rng rng = th_rng_seeded(seed);
            double u = th_uniform(&rng), v = th_uniform(&rng);
            if (i % 5 == 0) /* near the pole */
                u = 0.5 + (u - 0.5) * 1e-6, v = 0.5 + (v - 0.5) * 1e-6;
            if (i % 5 == 1) /* near the rim */
                u = u < 0.5 ? u * 1e-9 : 1 - (1 - u) * 1e-9;
            check_point(u, v, R, &s, seed);
        }
    }
    th_measure_le("offset: max | |p| - R | / R", s.sphere, 4 * eps);
    printf("offset: max |p - ref| / R = %.3g\n", s.ref);
    th_measure_le("offset: max err / bound vs quad reference", s.ref_ratio, 1.0);
    th_measure_le("offset: max negative z", s.neg_z, 0.0);
    /* the direction of (x, y) equals that of (u', v'): a few roundings */
    th_measure_le("offset: max |sin angle((x,y), (u',v'))|", s.radial, 4 * eps);
    th_measure_le("inverse: max |du|,|dv| for max(|u'|,|v'|) >= 1e-3", s.rt_interior, 1e-12);
    /* Near the pole the inverse may recover r from z = R sqrt(1 − r²), which
     * loses half the digits there (r ≈ sqrt(2 (1 − z/R)) with a 2^-53 error
     * in z/R gives Δr ≈ 1e-8): 1e-7 is the honest limit in that zone. */
    th_measure_le("inverse: max |du|,|dv| within 1e-3 of the pole", s.rt_pole_zone, 1e-7);

    /* pole, rim, rings */
    for (size_t k = 0; k < sizeof radii / sizeof radii[0]; k++) {
        double R = radii[k];
        dr_vec3 pole = dr_hemisphere_offset(0.5, 0.5, R);
        th_check(pole.x == 0 && pole.y == 0 && pole.z == R,
                 "pole R=%g: (%.17g %.17g %.17g)", R, pole.x, pole.y, pole.z);
        double iu = -1, iv = -1;
        dr_vec3 pz = {0, 0, R};
        dr_hemisphere_uv(pz, R, &iu, &iv);
        th_check(iu == 0.5 && iv == 0.5, "uv at the pole R=%g: (%.17g, %.17g)", R, iu, iv);
        double rim = 0, ring_spread = 0, ring_ref = 0;
        /* the outer ring: u or v ∈ {0, 1}, every other coordinate on a fine
         * grid and random */
        for (int i = 0; i <= 4096; i++) {
            double t = i / 4096.0;
            th_rng rng = th_rng_seeded(77000ull + (unsigned long long)i);
            double t2 = th_uniform(&rng);
            double pts[8][2] = {{0, t}, {1, t}, {t, 0}, {t, 1}, {0, t2}, {1, t2}, {t2, 0}, {t2, 1}};
            for (int q = 0; q < 8; q++) {
                dr_vec3 p = dr_hemisphere_offset(pts[q][0], pts[q][1], R);
                UPD(rim, fabs(p.z) / R);
            }
        }
        /* each ring r = m/G (exact) has one z for every point on it */
        for (int m = 0; m <= G / 2; m++) {
            double r = (double)m / (G / 2);
            quad zref = (quad)R * sqrtq(1 - (quad)r * (quad)r);
            double zmin = HUGE_VAL, zmax = -HUGE_VAL;
            /* the square ring |u'| or |v'| = r: u = (1 ± r)/2 (exact), other
             * coordinate sweeps [−r, r] */
            for (int i = 0; i <= 2 * m; i++) {
                double o = (m == 0) ? 0 : -r + (double)i / (G / 2);
                double a = (1 + r) / 2, b = (1 - r) / 2, c = (1 + o) / 2;
                double pts[4][2] = {{a, c}, {b, c}, {c, a}, {c, b}};
                for (int q = 0; q < 4; q++) {
                    dr_vec3 p = dr_hemisphere_offset(pts[q][0], pts[q][1], R);
                    if (p.z < zmin) zmin = p.z;
                    if (p.z > zmax) zmax = p.z;
                    double zr = (double)(zref / (quad)R);
                    double bz = R * (2 * eps + 4 * eps / (zr + sqrt(2 * eps)));
                    double e = fabs((double)((quad)p.z - zref));
                    UPD(ring_ref, e / bz);
                }
            }
            UPD(ring_spread, (zmax - zmin) / R);
        }
        char name[128];
        /* sqrt(1 − 1) = 0 exactly; allow 2 eps R for an evaluation that reaches
         * z through another route */
        snprintf(name, sizeof name, "R=%g: outer ring max |z| / R", R);
        th_measure_le(name, rim, 2 * eps);
        /* z depends on r alone: every point of one ring gets the same z up to
         * the rounding of z (bound 2 eps R + conditioned sqrt term) */
        snprintf(name, sizeof name, "R=%g: rings: max |z - R sqrt(1-r^2)| / bound", R);
        th_measure_le(name, ring_ref, 1.0);
        printf("R=%g: rings: max spread of z within one ring / R = %.3g\n", R, ring_spread);
        th_check(ring_spread <= 8 * eps, "ring spread %.3g", ring_spread);
    }

    /* the frame */
    {
        double worst = 0;
        dr_vec3 fixed[] = {
            {1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1},
            {1, 0, -0.0}, {0, 1, -0.0}, {-0.0, -0.0, -1}, {0.0, -0.0, 1},
        };
        for (size_t i = 0; i < sizeof fixed / sizeof fixed[0]; i++) {
            double e = frame_error(fixed[i]);
            if (!th_check(e <= 4 * eps, "frame pole (%g %g %g): error %.3g", fixed[i].x,
                          fixed[i].y, fixed[i].z, e))
                worst = HUGE_VAL;
            UPD(worst, e);
        }
        /* near −z (and +z): tiny tilts, both signs, down to subnormal */
        for (int k = 1; k <= 320; k += 7) {
            double t = pow(10.0, -k);
            double sgn[4][2] = {{1, 1}, {-1, 1}, {1, -1}, {-1, -1}};
            for (int q = 0; q < 4; q++) {
                dr_vec3 a = unit(sgn[q][0] * t, sgn[q][1] * t, -1);
                dr_vec3 b = unit(sgn[q][0] * t, 0, -1);
                dr_vec3 c = unit(0, sgn[q][1] * t, 1);
                double e = frame_error(a);
                UPD(worst, e);
                e = frame_error(b);
                UPD(worst, e);
                e = frame_error(c);
                UPD(worst, e);
            }
        }
        for (int i = 0; i < 200000; i++) {
            unsigned long long seed = 9000000ull + (unsigned long long)i;
            th_rng rng = th_rng_seeded(seed);
            double z = 2 * th_uniform(&rng) - 1, ph = 6.283185307179586 * th_uniform(&rng);
            if (i % 4 == 0)
                z = -1 + th_uniform(&rng) * 1e-6; /* the usual singular spot */
            double sxy = sqrt(1 - z * z);
            dr_vec3 p = unit(sxy * cos(ph), sxy * sin(ph), z);
            double e = frame_error(p);
            if (e > 4 * eps && worst <= 4 * eps)
                printf("  frame worst so far at seed %llu\n", seed);
            UPD(worst, e);
        }
        /* |tx|, |ty| = 1, mutual dots = 0, tx × ty = pole: each a few roundings
         * of unit-sized terms, and the pole is unit to ≈ eps: 4 eps */
        th_measure_le("frame: max orthonormality / handedness error", worst, 4 * eps);
    }
    return th_finish("test_hemisphere");
}
