/* hemisphere.c — model.md §3: the hemisphere parametrisation, its inverse,
 * the visible cap parametrisation and the hemisphere frame, the kernels of
 * kernels/hemisphere.h in double. */
#include "dropref/dr_optics.h"
#include "kernels/hemisphere.h"

dr_vec3 dr_hemisphere_offset(double u, double v, double radius)
{
    return drk_hemisphere_offset(u, v, radius);
}

dr_vec3 dr_cap_offset(double u, double v, double radius, double q)
{
    return drk_cap_offset(u, v, radius, q);
}

void dr_hemisphere_uv(dr_vec3 offset, double radius, double *u, double *v)
{
    drk_uv uv = drk_hemisphere_uv(offset, radius);
    *u = uv.u;
    *v = uv.v;
}

void dr_hemisphere_frame(dr_vec3 pole, dr_vec3 *tx, dr_vec3 *ty)
{
    drk_frame f = drk_hemisphere_frame(pole);
    *tx = f.tx;
    *ty = f.ty;
}
