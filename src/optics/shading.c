/* shading.c — model.md §7: Table 1, the diffuse and specular
 * lobes, Bouguer–Beer attenuation. */
#include <math.h>

#include "dropref/dr_optics.h"
#include "vec3.h"

static const double pi = 3.14159265358979323846264338327950;

dr_factors dr_table1(dr_surface surface, dr_arrival arrival, double t_view,
                     double t_light)
{
    dr_factors f;
    if (surface == DR_SURFACE_FRONT) {
        if (arrival == DR_ARRIVAL_DIRECT) {
            f.diffuse = 1.0;
            f.specular = 1.0 - t_light;
        } else {
            f.diffuse = t_light;
            f.specular = t_view * t_light;
        }
    } else {
        if (arrival == DR_ARRIVAL_DIRECT) {
            f.diffuse = t_view;
            f.specular = t_light * t_view;
        } else {
            f.diffuse = t_light * t_view;
            f.specular = t_light * (1.0 - t_light) * t_view;
        }
    }
    return f;
}

double dr_diffuse_lobe(dr_vec3 normal, dr_vec3 to_light)
{
    return fabs(v3_dot(normal, to_light)) / pi;
}

double dr_specular_lobe(dr_vec3 normal, dr_vec3 to_light, dr_vec3 to_viewer,
                        double roughness)
{
    /* N on the light's side; the viewer mirrored onto that side when the
     * lobe is seen through the surface (model.md §7 "specular lobe"). */
    double nl = v3_dot(normal, to_light);
    if (nl < 0.0) {
        normal = v3_scale(normal, -1.0);
        nl = -nl;
    }
    double nv = v3_dot(normal, to_viewer);
    if (nv < 0.0) {
        to_viewer = v3_combine(to_viewer, 1.0, normal, -2.0 * nv);
        nv = -nv;
    }
    if (nl <= 0.0 || nv <= 0.0)
        return 0.0;
    dr_vec3 h = v3_add(to_light, to_viewer);
    double hl = v3_length(h);
    if (hl == 0.0)
        return 0.0; /* defensive: l = −v cannot happen with both on one side */
    h = v3_scale(h, 1.0 / hl);
    double nh = v3_dot(normal, h);
    double vh = v3_dot(to_viewer, h);
    if (nh <= 0.0 || vh <= 0.0)
        return 0.0;
    /* Beckmann: D = exp(−tan² θh / m²) / (π m² cos⁴ θh). */
    double m2 = roughness * roughness;
    double nh2 = nh * nh;
    double tan2 = (1.0 - nh2) / nh2;
    double d = exp(-tan2 / m2) / (pi * m2 * nh2 * nh2);
    /* V-cavity masking–shadowing (Cook & Torrance 1982). */
    double g = fmin(1.0, fmin(2.0 * nh * nv / vh, 2.0 * nh * nl / vh));
    /* D G / (4 (N·l)(N·v)) · (N·l) */
    return d * g / (4.0 * nv);
}

double dr_beer(double chi, double length)
{
    return exp(-chi * length);
}
