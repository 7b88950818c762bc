/* entry.h — the kernels of docs/model.md §6: where does refracted
 * directional light enter the sphere to reach a given point? All paths,
 * both signs of cos ξ (C: src/optics/entry.c; GLSL: the kernels).
 *
 * The unknown is t = sin β. Two forms of the same condition are used:
 *   the entry quartic f(t) (eq. 1, the paper's form, cheap: Newton runs on it),
 *   the entry residual g(t) = sin(2β − φ) − c (unsquared: no spurious roots).
 * f = −g · (A + B) with A = 2t cos β cos φ ≥ 0 and B = c + n t (1 − 2t²), and
 * A + B = 2A ≥ 0 at every root of g, so f and g share the roots that matter.
 * g is monotonic on each side of the turning point of the deviation ξ(φ), so
 * each monotonic sub-interval holds at most one root of g: a sign change of g
 * over it is both the existence test and the bracket that safeguards Newton
 * (root.h).
 */
#ifndef DROPREF_KERNELS_ENTRY_H
#define DROPREF_KERNELS_ENTRY_H

#include "fresnel.h"
#include "hemisphere.h"
#include "lang.h"
#include "refraction.h"
#include "root.h"

/* The tolerances that depend on the precision: the most steps of the exact
 * solve (it converges in a handful; the bound only ends a search that
 * cannot), the smallest cos ξ = |L × m| whose square is a normal number
 * (below it m = L), and the |Δa|² under which two roots are one path. */
#ifdef DRK_GLSL
#define DRK_ENTRY_EXACT_STEPS 32
#define DRK_ENTRY_AXIAL_COS_XI 1e-18
#define DRK_ENTRY_SAME_PATH_SQ 1e-12
#else
#define DRK_ENTRY_EXACT_STEPS 200
#define DRK_ENTRY_AXIAL_COS_XI 1e-150
#define DRK_ENTRY_SAME_PATH_SQ 1e-24
#endif

/* **Entry quartic** f(t), eq. (1); c = ±cos ξ. */
DRK_FN drk_real drk_entry_quartic(drk_real n, drk_real c, drk_real t)
{
    drk_real nc = n * c;
    return (((4.0 * t - 4.0 * nc) * t + (n * n - 4.0)) * t + 2.0 * nc) * t + c * c;
}

DRK_FN drk_real drk_entry_quartic_slope(drk_real n, drk_real c, drk_real t)
{
    drk_real nc = n * c;
    return ((16.0 * t - 12.0 * nc) * t + 2.0 * (n * n - 4.0)) * t + 2.0 * nc;
}

/* **Entry residual** g(t) = sin(2β − φ) − c. */
DRK_FN drk_real drk_entry_residual(drk_real n, drk_real c, drk_real t)
{
    drk_real cos_beta = sqrt_one_minus_sq(t);
    drk_real cos_phi = sqrt_one_minus_sq(n * t);
    /* sin(2β − φ) = 2 sin β cos β cos φ − (1 − 2 sin² β) sin φ */
    return 2.0 * t * cos_beta * cos_phi - n * t * (1.0 - 2.0 * t * t) - c;
}

/* dg/dt; infinite at grazing entry (cos φ = 0), where the bracket takes over. */
DRK_FN drk_real drk_entry_residual_slope(drk_real n, drk_real t)
{
    drk_real cos_beta = sqrt_one_minus_sq(t);
    drk_real cos_phi = sqrt_one_minus_sq(n * t);
    if (cos_beta == 0.0 || cos_phi == 0.0)
        return DRK_INFINITY;
    return 2.0 * cos_beta * cos_phi - 2.0 * t * t * cos_phi / cos_beta
           - 2.0 * n * n * t * t * cos_beta / cos_phi - n + 6.0 * n * t * t;
}

/* **Entry deviation** ξ(φ) = π/2 + φ − 2 arcsin(sin φ / n). */
DRK_FN drk_real drk_entry_deviation(drk_real n, drk_real phi)
{
    return DR_HALF_PI + phi - 2.0 * drk_asin(sin(phi) / n);
}

/* **Entry turning point**: sin β at the turning point of ξ(φ); 0 when
 * n ≥ 2 (none), 1/n when n ≤ 1. */
DRK_FN drk_real drk_entry_turning_t(drk_real n)
{
    if (n >= 2.0)
        return 0.0;
    if (n <= 1.0)
        return 1.0 / n;
    /* cos² φ₁ = (n² − 1)/3  ⇔  sin² φ₁ = (4 − n²)/3, and t₁ = sin φ₁ / n. */
    return sqrt((4.0 - n * n) / 3.0) / n;
}

DRK_STRUCT(drk_entry_path)
    drk_real t;            /* sin β, the root */
    drk_real phi;          /* incidence angle at the entry point */
    drk_real beta;         /* refraction angle at the entry point */
    drk_vec3 entry_normal; /* outer normal a at the entry point */
    drk_vec3 chord_dir;    /* unit direction of the light inside, a → m */
    drk_real path_length;  /* inside, on the unit sphere: 2 cos β */
    drk_real transmission; /* Fresnel T of the path (one crossing) */
    int side;              /* +1: entry on m's side of L; −1: the opposite side */
    int iterations;        /* refinement steps spent */
    drk_real residual;     /* g at the returned t */
DRK_END(drk_entry_path)

DRK_STRUCT(drk_entry_paths)
    bool lit_directly; /* (L, m) < 0: no refracted path is looked for */
    int count;         /* refracted paths, sorted by t, then by side */
    drk_entry_path paths[DR_ENTRY_MAX_PATHS];
DRK_END(drk_entry_paths)

/* The root of g in [a, b] (g(a) = ga, g(b) = gb of opposite signs):
 * iterations ≥ 0 Newton steps on the quartic f (the paper's iteration), or
 * DR_ENTRY_EXACT Newton on g until a step is below 2 ulp. */
DRK_FN drk_root drk_entry_refine_root(drk_real n, drk_real c, drk_real a, drk_real ga, drk_real b,
                                      drk_real gb, int iterations)
{
    bool exact = iterations == DR_ENTRY_EXACT;
    drk_root s = drk_root_begin(a, ga, b, gb, exact ? DRK_ENTRY_EXACT_STEPS : iterations, exact,
                                0.0);
    while (s.state != DRK_ROOT_DONE) {
        if (s.state == DRK_ROOT_WANTS_G)
            s = drk_root_take_g(s, drk_entry_residual(n, c, s.t));
        else if (exact)
            s = drk_root_take_step(s, s.gt / drk_entry_residual_slope(n, s.t));
        else
            s = drk_root_take_step(s, drk_entry_quartic(n, c, s.t) /
                                          drk_entry_quartic_slope(n, c, s.t));
    }
    return s;
}

/* The path for root t on `side` in the plane of L and X. */
DRK_FN drk_entry_path drk_entry_make_path(drk_real n, drk_vec3 light, drk_vec3 x_axis, int side,
                                          drk_real t, int spent, drk_real residual)
{
    drk_entry_path p;
    drk_real sin_phi = n * t;
    if (sin_phi > 1.0)
        sin_phi = 1.0; /* defensive: the bracket keeps t ≤ 1/n */
    drk_real cos_phi = sqrt_one_minus_sq(sin_phi);
    p.t = t;
    p.phi = drk_asin(sin_phi);
    p.beta = drk_asin(t);
    /* a = −cos φ L ± sin φ X: incidence angle φ, on the requested side. */
    p.entry_normal = v3_combine(light, -cos_phi, x_axis, DRK_REAL(side) * sin_phi);
    /* Inside direction: Snell at a with η = 1/n. */
    drk_real cos_beta = sqrt_one_minus_sq(t);
    p.chord_dir = drk_snell_direction(light, p.entry_normal, 1.0 / n, cos_phi, cos_beta);
    p.path_length = 2.0 * cos_beta;
    p.transmission = drk_fresnel_unpolarized(n, cos_phi, false).t;
    p.side = side;
    p.iterations = spent;
    p.residual = residual;
    return p;
}

/* **Entry solve**: all refracted paths of directional light (unit
 * propagation direction `light`) reaching the point of the unit sphere with
 * unit outer normal `normal`; iterations ≥ 0 Newton steps on the quartic
 * per root after the initial guess, or DR_ENTRY_EXACT. */
DRK_FN drk_entry_paths drk_entry_solve(drk_real n, drk_vec3 light, drk_vec3 normal, int iterations)
{
    drk_entry_paths r;
    r.count = 0;
    r.lit_directly = v3_dot(light, normal) < 0.0;
    if (r.lit_directly)
        return r;
    /* cos ξ = |L × m| (accurate near the antipode, where 1 − sin² ξ is not);
     * X = the unit component of m perpendicular to L, = (L × m) × L / cos ξ. */
    drk_vec3 lxm = v3_cross(light, normal);
    drk_real cos_xi = v3_length(lxm);
    drk_vec3 x_axis;
    if (cos_xi > DRK_ENTRY_AXIAL_COS_XI) {
        x_axis = v3_normalize(v3_cross(lxm, light));
    } else {
        /* m = L: every plane through L is a plane of incidence; model.md fixes
         * X as the first axis of the hemisphere frame of L. */
        cos_xi = 0.0;
        x_axis = drk_hemisphere_frame(light).tx;
    }

    /* Monotonic sub-intervals of t ∈ [0, 1/n], split at the turning point. */
    drk_real t_max = 1.0 / n;
    drk_real t_turn = drk_entry_turning_t(n);
    int pieces = (t_turn > 0.0 && t_turn < t_max) ? 2 : 1;
    drk_real ends[3];
    ends[0] = 0.0;
    ends[1] = pieces == 2 ? t_turn : t_max;
    ends[2] = t_max;

    for (int side = 1; side >= -1; side -= 2) {
        drk_real c = DRK_REAL(side) * cos_xi;
        for (int k = 0; k < pieces; k++) {
            drk_real a = ends[k], ga = drk_entry_residual(n, c, a);
            drk_real b = ends[k + 1], gb = drk_entry_residual(n, c, b);
            drk_real t = a, residual = 0.0;
            int spent = 0;
            if (ga == 0.0) {
                t = a;
            } else if (gb == 0.0) {
                t = b;
            } else if ((ga < 0.0) != (gb < 0.0)) {
                drk_root s = drk_entry_refine_root(n, c, a, ga, b, gb, iterations);
                t = s.t;
                residual = s.gt;
                spent = s.steps;
            } else {
                continue; /* no sign change: no path on this piece */
            }
            drk_entry_path p = drk_entry_make_path(n, light, x_axis, side, t, spent, residual);
            /* One path per entry normal (the axial path at m = L, a root at
             * the shared end of two pieces). */
            bool known = false;
            for (int i = 0; i < r.count && !known; i++) {
                drk_vec3 d = v3_sub(r.paths[i].entry_normal, p.entry_normal);
                if (v3_dot(d, d) <= DRK_ENTRY_SAME_PATH_SQ)
                    known = true;
            }
            if (known || r.count == DR_ENTRY_MAX_PATHS)
                continue; /* defensive: the geometry allows at most three */
            /* Insertion keeps the paths sorted by t, then by side. */
            int i = r.count;
            r.count++;
            while (i > 0 && (r.paths[i - 1].t > p.t ||
                             (r.paths[i - 1].t == p.t && r.paths[i - 1].side < p.side))) {
                r.paths[i] = r.paths[i - 1];
                i--;
            }
            r.paths[i] = p;
        }
    }
    return r;
}

#endif
