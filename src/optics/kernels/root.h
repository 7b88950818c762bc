/* root.h — the bracketed safeguarded Newton iteration: the one root finder
 * of the optics (the entry solve of docs/model.md §6, in C and in GLSL;
 * C callers with a function to hand use drk_root_solve in
 * src/optics/root_solve.h, built on this).
 *
 * GLSL has no function pointers, so the search is a value the caller drives
 * rather than a function it hands a callback to: the search says what it
 * needs next — g at its point t, or the Newton step there — and the caller,
 * who knows the function, evaluates it and hands the number back:
 *
 *     drk_root s = drk_root_begin(a, g(a), b, g(b), max_steps, true, 0.0);
 *     while (s.state != DRK_ROOT_DONE) {
 *         if (s.state == DRK_ROOT_WANTS_G)
 *             s = drk_root_take_g(s, g(s.t));
 *         else
 *             s = drk_root_take_step(s, g(s.t) / g'(s.t)); // s.gt is g(s.t)
 *     }
 *     root s.t, residual s.gt, Newton steps s.steps
 *
 * The step may come from another function with the same root (the entry
 * solve's paper iteration steps on the quartic f while the bracket follows
 * g). The iteration:
 *  - [a, b] brackets the root: g(a), g(b) of opposite signs, neither 0;
 *  - the first point is the bracket's secant point (its midpoint when that
 *    falls outside), and every point shrinks the bracket by the sign of g;
 *  - a Newton step that leaves the bracket (or is not finite) is replaced by
 *    the bracket's secant point, or by its midpoint every other time, so a
 *    stuck end cannot stall it;
 *  - it stops at g = 0, at max_steps steps, or when a step lands where it
 *    stands; with `converge` also at a step of 2 ulp of max(|t|, scale) or
 *    a bracket of 4 ulp of max(|a|, |b|, scale), and then returns the best
 *    of its point and the bracket's ends (smallest |g|). scale = 0 makes
 *    both tolerances relative; scale = 1 makes them absolute below 1 (a
 *    relative test never ends at a root near 0).
 */
#ifndef DROPREF_KERNELS_ROOT_H
#define DROPREF_KERNELS_ROOT_H

#include "lang.h"

/* What the search needs next. */
#define DRK_ROOT_WANTS_G 0    /* g at s.t: drk_root_take_g */
#define DRK_ROOT_WANTS_STEP 1 /* the Newton step at s.t: drk_root_take_step */
#define DRK_ROOT_DONE 2       /* s.t, s.gt, s.steps are the answer */

DRK_STRUCT(drk_root)
    drk_real a, ga, b, gb; /* the bracket and g at its ends */
    drk_real t, gt;        /* the current point and g there */
    drk_real scale;        /* |t| below which the tolerances are absolute */
    int steps;             /* Newton steps taken (fallbacks included) */
    int max_steps;
    int fallbacks;         /* steps replaced by a bracket point */
    bool converge;         /* stop at 2 ulp and return the best point */
    int state;             /* DRK_ROOT_WANTS_G, _WANTS_STEP or _DONE */
DRK_END(drk_root)

DRK_FN drk_real drk_root_secant(drk_root s)
{
    return s.a + (s.b - s.a) * (s.ga / (s.ga - s.gb));
}

DRK_FN bool drk_root_inside(drk_root s, drk_real x)
{
    return x > s.a && x < s.b;
}

DRK_FN drk_root drk_root_begin(drk_real a, drk_real ga, drk_real b, drk_real gb, int max_steps,
                               bool converge, drk_real scale)
{
    drk_root s;
    s.a = a;
    s.ga = ga;
    s.b = b;
    s.gb = gb;
    s.scale = scale;
    s.steps = 0;
    s.max_steps = max_steps;
    s.fallbacks = 0;
    s.converge = converge;
    s.t = drk_root_secant(s);
    if (!drk_root_inside(s, s.t))
        s.t = 0.5 * (a + b);
    s.gt = 0.0;
    s.state = DRK_ROOT_WANTS_G;
    return s;
}

/* The search ends: with `converge` at the best of its point and the ends. */
DRK_FN drk_root drk_root_stop(drk_root s)
{
    if (s.converge) {
        if (drk_abs(s.ga) < drk_abs(s.gt)) {
            s.t = s.a;
            s.gt = s.ga;
        }
        if (drk_abs(s.gb) < drk_abs(s.gt)) {
            s.t = s.b;
            s.gt = s.gb;
        }
    }
    s.state = DRK_ROOT_DONE;
    return s;
}

/* g at s.t: the bracket shrinks to the side where g changes sign. */
DRK_FN drk_root drk_root_take_g(drk_root s, drk_real gt)
{
    s.gt = gt;
    if ((gt < 0.0) == (s.ga < 0.0)) {
        s.a = s.t;
        s.ga = gt;
    } else {
        s.b = s.t;
        s.gb = gt;
    }
    if (!(s.steps < s.max_steps) || gt == 0.0)
        return drk_root_stop(s);
    /* Collapsed to 4 ulp of max(|a|, |b|, scale), written as three tests
     * (no call of fmax in C). */
    drk_real w = drk_abs(s.b - s.a), ulps = 4.0 * DRK_EPSILON;
    if (s.converge && (w <= ulps * drk_abs(s.a) || w <= ulps * drk_abs(s.b) ||
                       w <= ulps * s.scale || s.b == s.a))
        return drk_root_stop(s);
    s.state = DRK_ROOT_WANTS_STEP;
    return s;
}

/* The Newton step at s.t: the next point is s.t − newton_step. */
DRK_FN drk_root drk_root_take_step(drk_root s, drk_real newton_step)
{
    /* A step of 2 ulp of max(|t|, scale): converged to the precision of g. */
    drk_real size = drk_abs(newton_step), ulps = 2.0 * DRK_EPSILON;
    if (s.converge && (size <= ulps * drk_abs(s.t) || size <= ulps * s.scale))
        return drk_root_stop(s);
    drk_real next = s.t - newton_step;
    if (!drk_root_inside(s, next)) {
        s.fallbacks++;
        next = (s.fallbacks & 1) != 0 ? drk_root_secant(s) : 0.5 * (s.a + s.b);
        if (!drk_root_inside(s, next))
            next = 0.5 * (s.a + s.b);
    }
    s.steps++;
    if (next == s.t)
        return drk_root_stop(s);
    s.t = next;
    s.state = DRK_ROOT_WANTS_G;
    return s;
}

#endif
