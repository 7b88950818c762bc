/* connection_direction.c — model.md §13 "directional connection": the paths
 * of a directional light through one sphere that leave it along a given
 * direction (a point at infinity: an orthographic camera, the far field).
 *
 * In the plane of the light direction L and the exit direction w (e1 = L,
 * e2 the unit component of w perpendicular to L, w at the polar angle
 * Θ ∈ (0, π)), the paths are the roots of the deviation α(φ) ≡ Θ
 * (mod 2π): the connection angle of connection_branches.c with the point's
 * refraction term dropped. A parallel beam of irradiance E through a beam
 * element |b| db dψ_L leaves into the solid angle sin Θ |dα| dψ_L, so the
 * intensity is I = E r² ε F with the **far-field density**
 *
 *     F = dA / dΩ = |sin φ| cos φ / (sin Θ |α'(φ)|)     (unit sphere),
 *
 * the differential cross-section of the path over r², and ε its Fresnel
 * product (w, ws, wp) times the Beer factor of its length.
 */
#include <math.h>

#include "connection_internal.h"
#include "dropref/dr_optics.h"
#include "vec3.h"

dr_connection_result dr_connect_direction(double n, dr_vec3 light, dr_vec3 exit_dir, int order)
{
    dr_connection_result r;
    r.count = 0;
    double w1 = v3_dot(exit_dir, light);
    dr_vec3 perp = v3_combine(exit_dir, 1.0, light, -w1);
    double w2 = v3_length(perp);
    double len = v3_length(exit_dir);
    if (!(w2 > 1e-14 * len) || order < -1)
        return r; /* along ±L: the whole ring of a glory or the forward
                     direction, density infinite */
    dr_vec3 e2 = v3_scale(perp, 1.0 / w2);
    branch_map m = {n, HUGE_VAL, order};
    double phi[DR_CONNECTION_MAX_PATHS], residual[DR_CONNECTION_MAX_PATHS];
    double theta = atan2(w2, w1), sin_theta = w2 / len;
    int roots = branch_roots(&m, theta, phi, residual, DR_CONNECTION_MAX_PATHS);
    for (int i = 0; i < roots; i++) {
        dr_sphere_path *p = &r.paths[r.count++];
        connection_fill_path(n, order, phi[i], light, e2, p);
        double slope;
        (void)branch_angle(&m, phi[i], &slope);
        double denominator = sin_theta * fabs(slope);
        p->distance = HUGE_VAL;
        p->jacobian = denominator != 0.0 ? fabs(sin(phi[i])) * cos(phi[i]) / denominator
                                         : HUGE_VAL;
        p->residual = residual[i];
    }
    return r;
}
