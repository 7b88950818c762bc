/* shading.c — model.md §7: Table 1, the diffuse and specular lobes,
 * Bouguer–Beer attenuation, the kernels of kernels/shading.h in double. */
#include "dropref/dr_optics.h"
#include "kernels/shading.h"

dr_factors dr_table1(dr_surface surface, dr_arrival arrival, double t_view,
                     double t_light)
{
    drk_factors k = drk_table1(surface != DR_SURFACE_FRONT, arrival != DR_ARRIVAL_DIRECT,
                               t_view, t_light);
    dr_factors f = {k.diffuse, k.specular};
    return f;
}

double dr_diffuse_lobe(dr_vec3 normal, dr_vec3 to_light)
{
    return drk_diffuse_lobe(normal, to_light);
}

double dr_specular_lobe(dr_vec3 normal, dr_vec3 to_light, dr_vec3 to_viewer,
                        double roughness)
{
    return drk_specular_lobe(normal, to_light, to_viewer, roughness);
}

double dr_beer(double chi, double length)
{
    return drk_beer(chi, length);
}
