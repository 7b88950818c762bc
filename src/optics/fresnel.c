/* fresnel.c — model.md §5: unpolarised Fresnel reflectance and
 * transmittance, the kernel of kernels/fresnel.h in double. */
#include "dropref/dr_optics.h"
#include "kernels/fresnel.h"

dr_fresnel dr_fresnel_unpolarized(double n, double cos_i, dr_side side)
{
    drk_fresnel k = drk_fresnel_unpolarized(n, cos_i, side == DR_FROM_INSIDE);
    dr_fresnel f = {k.rs, k.rp, k.r, k.t, k.ts, k.tp, k.cos_t, k.tir};
    return f;
}

dr_fresnel dr_fresnel_sp(double n, double cos_i, dr_side side)
{
    return dr_fresnel_unpolarized(n, cos_i, side);
}
