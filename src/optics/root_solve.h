/* root_solve.h — the bracketed safeguarded Newton iteration of
 * kernels/root.h for C callers with a function to hand (internal to
 * src/optics): one call, a function pointer and its user data.
 *
 *     static double miss_g(void *user, double phi, double *slope)
 *     {
 *         return miss((const miss_ctx *)user, phi, slope, NULL);
 *     }
 *     drk_root_result r = drk_root_solve(miss_g, &ctx, a, ha, b, hb,
 *                                        200, 1, 1.0);
 *
 * The iteration, its stopping rules and its fallbacks are the kernel's
 * (kernels/root.h): a Newton step g/g' from every point, replaced by the
 * bracket's secant point or midpoint (alternately) when it leaves the
 * bracket. */
#ifndef DROPREF_OPTICS_ROOT_SOLVE_H
#define DROPREF_OPTICS_ROOT_SOLVE_H

/* g(t), and g'(t) in *slope (never NULL). A function without a derivative
 * stores 0: every step is then the bracket's secant point or midpoint,
 * alternately — a safeguarded regula falsi that at least halves the bracket
 * every two steps. */
typedef double (*drk_root_fn)(void *user, double t, double *slope);

typedef struct drk_root_result {
    int found;       /* 1: a root (an end where g is 0 included); 0: g(a) and
                        g(b) have the same sign, or the bracket is empty */
    double t;        /* the root */
    double g;        /* g(t) */
    int steps;       /* Newton steps taken (0 when an end is the root) */
    int fallbacks;   /* steps replaced by a bracket point */
} drk_root_result;

/* The root of g in [a, b], ga = g(a), gb = g(b) (a < b). max_steps ≥ 0;
 * converge: stop at a step of 2 ulp of max(|t|, scale) or a bracket of 4 ulp
 * of max(|a|, |b|, scale) and return the best point seen (smallest |g|);
 * without it, exactly max_steps steps unless g reaches 0. scale ≥ 0: 0 for
 * tolerances relative to t, 1 for absolute ones below 1 (a root near 0). */
drk_root_result drk_root_solve(drk_root_fn g, void *user, double a, double ga, double b,
                               double gb, int max_steps, int converge, double scale);

#endif
