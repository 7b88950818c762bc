/* refraction.c — model.md §4: Snell refraction and the view-ray chord. */
#include <math.h>

#include "dropref/dr_optics.h"
#include "vec3.h"

int dr_refract(dr_vec3 dir, dr_vec3 normal, double eta, dr_vec3 *out)
{
    double cos_i = -v3_dot(dir, normal);
    double sin2_t = eta * eta * (1.0 - cos_i) * (1.0 + cos_i);
    if (sin2_t > 1.0)
        return 0; /* total internal reflection */
    *out = snell_direction(dir, normal, eta, cos_i, sqrt(1.0 - sin2_t));
    return 1;
}

dr_view_chord dr_view_refract(double n, dr_vec3 dir, dr_vec3 normal)
{
    dr_view_chord c;
    c.cos_i = -v3_dot(dir, normal);
    if (c.cos_i < 0.0)
        c.cos_i = 0.0; /* defensive: a back-facing hit is treated as grazing */
    if (c.cos_i > 1.0)
        c.cos_i = 1.0;
    double sin_i = sqrt_one_minus_sq(c.cos_i);
    double sin_t = sin_i / n;
    c.cos_t = sqrt_one_minus_sq(sin_t);
    /* Entering the liquid: η = 1/n; never TIR from the less dense side. */
    double eta = 1.0 / n;
    c.inside_dir = snell_direction(dir, normal, eta, c.cos_i, c.cos_t);
    c.chord = 2.0 * c.cos_t;
    /* P_b = P_f + chord·T on the unit sphere, so the back normal is
     * n_b = n_f + 2 cos θt · T; renormalised to absorb rounding. */
    c.exit_normal = v3_normalize(v3_combine(normal, 1.0, c.inside_dir, c.chord));
    /* Leaving: the chord meets n_b at θt again, so the exit angle equals the
     * entry angle and TIR is impossible: Snell with η = n at −n_b,
     * E = n T − (n cos θt − cos θi) n_b. */
    double cos_in = v3_dot(c.inside_dir, c.exit_normal);
    double cos_out = sqrt_one_minus_sq(n * sqrt_one_minus_sq(cos_in));
    c.exit_dir = v3_normalize(snell_direction(c.inside_dir, v3_scale(c.exit_normal, -1.0), n,
                                              cos_in, cos_out));
    return c;
}
