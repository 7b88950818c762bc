/* root_solve.c — the kernel of kernels/root.h driven by a function pointer. */
#include "root_solve.h"

#include "kernels/root.h"

drk_root_result drk_root_solve(drk_root_fn g, void *user, double a, double ga, double b,
                               double gb, int max_steps, int converge, double scale)
{
    drk_root_result r = {0, 0.5 * (a + b), 0.0, 0, 0};
    if (ga == 0.0 || gb == 0.0) {
        r.found = 1;
        r.t = ga == 0.0 ? a : b;
        return r;
    }
    if (!(a < b) || (ga < 0.0) == (gb < 0.0)) {
        r.g = (double)NAN;
        return r;
    }
    drk_root s = drk_root_begin(a, ga, b, gb, max_steps, converge != 0, scale);
    double slope = 0.0;
    while (s.state != DRK_ROOT_DONE) {
        if (s.state == DRK_ROOT_WANTS_G) {
            slope = 0.0;
            s = drk_root_take_g(s, g(user, s.t, &slope));
        } else {
            /* g' = 0 (or none given): an infinite step, which the bracket
             * replaces. */
            s = drk_root_take_step(s, slope != 0.0 ? s.gt / slope : DRK_INFINITY);
        }
    }
    r.found = 1;
    r.t = s.t;
    r.g = s.gt;
    r.steps = s.steps;
    r.fallbacks = s.fallbacks;
    return r;
}
