/* lod.c — model.md §2: the LOD sector formula and the tessellation levels
 * that keep its bound for the quad-to-hemisphere mapping: the input checks,
 * and the kernels of kernels/lod.h in double. */
#include <math.h>

#include "dropref/dr_optics.h"
#include "kernels/lod.h"

static int positive_finite(double x) { return isfinite(x) && x > 0.0; }

double dr_lod_ring_max_sector(int level)
{
    return drk_lod_ring_max_sector(level);
}

int dr_lod_bound_keeping_level(double alpha)
{
    return drk_lod_bound_keeping_level(alpha);
}

dr_status dr_lod_compute(const dr_lod_desc *desc, dr_lod *out, dr_error *err)
{
    if (!desc || !out)
        return dr_error_set(err, DR_ERR_INVALID, "lod: desc and out must not be NULL");
    if (!positive_finite(desc->radius))
        return dr_error_set(err, DR_ERR_INVALID, "lod: radius must be finite and > 0 (got %g)", desc->radius);
    if (!desc->ortho && !positive_finite(desc->distance))
        return dr_error_set(err, DR_ERR_INVALID, "lod: distance must be finite and > 0 (got %g)", desc->distance);
    if (desc->width <= 0)
        return dr_error_set(err, DR_ERR_INVALID, "lod: width must be > 0 (got %d)", desc->width);
    if (desc->height <= 0)
        return dr_error_set(err, DR_ERR_INVALID, "lod: height must be > 0 (got %d)", desc->height);
    if (!positive_finite(desc->sx))
        return dr_error_set(err, DR_ERR_INVALID, "lod: sx must be finite and > 0 (got %g)", desc->sx);
    if (!positive_finite(desc->sy))
        return dr_error_set(err, DR_ERR_INVALID, "lod: sy must be finite and > 0 (got %g)", desc->sy);
    if (!positive_finite(desc->dp))
        return dr_error_set(err, DR_ERR_INVALID, "lod: dp must be finite and > 0 (got %g)", desc->dp);
    if (desc->cap < 0)
        return dr_error_set(err, DR_ERR_INVALID, "lod: cap must be >= 0 (got %d)", desc->cap);

    double d = desc->ortho ? 1.0 : desc->distance;
    double s = desc->sx > desc->sy ? desc->sx : desc->sy;
    double px = desc->width > desc->height ? desc->width : desc->height;
    /* α = 2 acos(1 − q); the arccos argument at −1 (q ≥ 2): even a single
     * point is within Δp of the projected disk. */
    double arg = 1.0 - drk_lod_q(desc->radius, d, s, px, desc->dp);
    int below = arg <= -1.0;
    drk_lod k = drk_lod_levels(below ? DR_TWO_PI : 2.0 * acos(arg), below, desc->cap);
    dr_lod r = {k.alpha, k.sectors, k.below_tolerance, k.paper_level, k.edge_level, k.level,
                k.bound_holds};
    *out = r;
    return DR_OK;
}
