/* entry.c — model.md §6: where does refracted directional light enter the
 * sphere to reach a given point? The kernels of kernels/entry.h (the entry
 * quartic, residual, deviation, turning point and the solve, on the
 * bracketed Newton iteration of kernels/root.h) in double. */
#include "dropref/dr_optics.h"
#include "kernels/entry.h"

double dr_entry_quartic(double n, double c, double t)
{
    return drk_entry_quartic(n, c, t);
}

double dr_entry_residual(double n, double c, double t)
{
    return drk_entry_residual(n, c, t);
}

double dr_entry_deviation(double n, double phi)
{
    return drk_entry_deviation(n, phi);
}

double dr_entry_turning_t(double n)
{
    return drk_entry_turning_t(n);
}

dr_entry_result dr_entry_solve(double n, dr_vec3 light, dr_vec3 normal, int iterations)
{
    drk_entry_paths k = drk_entry_solve(n, light, normal, iterations);
    dr_entry_result r;
    r.lit = k.lit_directly ? DR_LIT_DIRECT : k.count > 0 ? DR_LIT_REFRACTED : DR_LIT_NONE;
    r.count = k.count;
    for (int i = 0; i < k.count; i++) {
        const drk_entry_path *p = &k.paths[i];
        dr_entry_path q = {p->t, p->phi, p->beta, p->entry_normal, p->chord_dir, p->path_length,
                           p->transmission, p->side, p->iterations, p->residual};
        r.paths[i] = q;
    }
    return r;
}
