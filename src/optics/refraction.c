/* refraction.c — model.md §4: Snell refraction and the view-ray chord, the
 * kernels of kernels/refraction.h in double. */
#include "dropref/dr_optics.h"
#include "kernels/refraction.h"

int dr_refract(dr_vec3 dir, dr_vec3 normal, double eta, dr_vec3 *out)
{
    drk_refraction r = drk_refract(dir, normal, eta);
    if (!r.refracted)
        return 0; /* total internal reflection: *out unchanged */
    *out = r.dir;
    return 1;
}

dr_view_chord dr_view_refract(double n, dr_vec3 dir, dr_vec3 normal)
{
    drk_view_chord k = drk_view_chord_enter(n, dir, normal);
    /* Leaving: the chord meets n_b at θt again, so the exit angle equals the
     * entry angle and TIR is impossible: Snell with η = n at −n_b,
     * E = n T − (n cos θt − cos θi) n_b, both angles re-measured at P_b
     * (GLSL takes the entry cosines: kernels/refraction.h says why). */
    double cos_in = v3_dot(k.inside_dir, k.exit_normal);
    double cos_out = sqrt_one_minus_sq(n * sqrt_one_minus_sq(cos_in));
    k.exit_dir = v3_normalize(drk_snell_direction(k.inside_dir, v3_scale(k.exit_normal, -1.0), n,
                                                  cos_in, cos_out));
    dr_view_chord c = {k.cos_i, k.cos_t, k.chord, k.inside_dir, k.exit_normal, k.exit_dir};
    return c;
}
