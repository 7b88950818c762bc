/* entry_check.h — one entry-point case checked against the reference
 * (entry_reference.h), the statistics the entry tests gather over many
 * cases and hold to their bounds, and the generators of their cases.
 *
 * Measured per case: paths missed and spurious, the error in t = sin β and
 * in the entry normal against the root's own conditioning, the residual,
 * the consistency of each returned path (chord, length, angles, Fresnel T
 * in __float128), the lit status, the ordering and side of the paths, and
 * (for the random set) the error after a fixed number of Newton steps.
 */
#ifndef DROPREF_TEST_ENTRY_CHECK_H
#define DROPREF_TEST_ENTRY_CHECK_H

#include <stdio.h>

#include "entry_reference.h"
#include "harness.h"

/* A solver path matches a reference root when the entry normals are this
 * close (plus the root's own conditioning). */
#define MATCH_TOL 1e-6
/* A path near an ambiguous location (caustic, grazing end) is not spurious. */
#define AMBIGUOUS_RADIUS 1e-4

enum { SWEEP_LEVELS = 8 };
static const int sweep_iterations[SWEEP_LEVELS] = {0, 1, 2, 3, 4, 6, 8,
                                                   DR_ENTRY_EXACT};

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

static inline void note(stats *st, const char *label, const char *what, double n,
                        dr_vec3 L, dr_vec3 m)
{
    if (st->printed++ < 12)
        printf("  [%s] %s: n=%.17g L=(%.17g, %.17g, %.17g) m=(%.17g, %.17g, "
               "%.17g)\n",
               label, what, n, L.x, L.y, L.z, m.x, m.y, m.z);
}

static inline double dmax(double a, double b) { return a > b ? a : b; }

/* Near grazing the entry normal is ill-conditioned in t, the solver's
 * variable: φ = asin(n t) moves by n δt / cos φ, and one ulp of t near 1/n
 * already spans cos φ ~ 1e-8. The bound a double t allows: */
static inline double grazing_bound(double n, double cos_phi)
{
    return 4 * n * DBL_EPSILON / dmax(cos_phi, 1e-8);
}

static inline double geo_tol_of(double n, double cos_phi)
{
    return 1e-13 + grazing_bound(n, cos_phi);
}

/* The plane of L and m as quad unit vectors; at m = ±L the X of
 * dr_hemisphere_frame (the documented convention). */
static inline void plane_of(dr_vec3 L, dr_vec3 m, qv *Lq, qv *Xq, qd *p, qd *q)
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
static inline int run_case(const scan_grid *g, double n, dr_vec3 L, dr_vec3 m,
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

static inline dr_vec3 random_dir(th_rng *rng)
{
    double z = 2 * th_uniform(rng) - 1;
    double az = 2 * (double)PI_L * th_uniform(rng);
    double r = sqrt(fmax(0, 1 - z * z));
    dr_vec3 v = {r * cos(az), r * sin(az), z};
    return v;
}

static inline dr_vec3 unit_d(dr_vec3 v)
{
    double s = 1 / sqrt(v.x * v.x + v.y * v.y + v.z * v.z);
    dr_vec3 r = {v.x * s, v.y * s, v.z * s};
    return r;
}

/* A unit vector perpendicular to L, random azimuth. */
static inline dr_vec3 random_perp(th_rng *rng, dr_vec3 L)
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
static inline dr_vec3 point_at_xi(dr_vec3 L, dr_vec3 X, qd xi)
{
    qv v = qv_axpy(sinq(xi), qv_of(L), qv_scale(cosq(xi), qv_of(X)));
    return vd_of(qv_unit(v));
}

/* The forward trace of an entry at incidence φ on side s: the point reached. */
static inline dr_vec3 point_from_entry(dr_vec3 L, dr_vec3 X, qd n, qd phi, int s)
{
    qd ax = -cosq(phi), ay = s * sinq(phi), ex, ey;
    trace_q(1 / n, ax, ay, &ex, &ey);
    return vd_of(qv_unit(qv_axpy(ex, qv_of(L), qv_scale(ey, qv_of(X)))));
}

/* ξ(φ) traced: angle of the exit point, sin ξ = e·L, cos ξ = e·X, entry on
 * the +X side. */
static inline qd traced_deviation(qd n, qd phi)
{
    qd ex, ey;
    trace_q(1 / n, -cosq(phi), sinq(phi), &ex, &ey);
    return atan2q(ex, ey);
}

static inline qd turning_phi_q(qd n) { return acosq(sqrtq((n * n - 1) / 3)); }

static inline void print_stats(const char *name, const stats *st, int strict)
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

#endif
