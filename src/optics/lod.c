/* lod.c — model.md §2: the LOD sector formula and the tessellation levels
 * that keep its bound for the quad-to-hemisphere mapping. */
#include <math.h>

#include "dropref/dr_optics.h"

static const double two_pi = 6.283185307179586476925286766559;

static int positive_finite(double x) { return isfinite(x) && x > 0.0; }

double dr_lod_ring_max_sector(int level)
{
    /* The outer ring is the boundary of the square [−1,1]²; its vertices sit
     * at equal spacing 2/L along each edge and map radially to the circle, so
     * a vertex (1, s) lands at angle atan(s). The gaps are widest at the edge
     * midpoint: for even L a vertex sits there and the widest gap is
     * [0, 2/L]; for odd L the midpoint falls between two vertices, ±1/L. */
    if (level < 1)
        return two_pi;
    if (level % 2 == 0)
        return atan(2.0 / level);
    return 2.0 * atan(1.0 / level);
}

int dr_lod_bound_keeping_level(double alpha)
{
    if (!(alpha > 0.0))
        return 1 << 30; /* defensive: no finite level keeps a zero angle */
    if (alpha >= dr_lod_ring_max_sector(1))
        return 1;
    /* ring_max_sector(L) ≈ 2/L, and decreases with L (odd and even levels
     * interleave monotonically: 2 atan(1/L) > atan(2/(L+1)) > 2 atan(1/(L+2))),
     * so start from the estimate and step to the smallest level that fits. */
    double estimate = 2.0 / tan(alpha);
    if (estimate > (double)(1 << 29))
        return 1 << 30; /* far beyond any GL cap */
    int level = estimate > 1.0 ? (int)estimate : 1;
    while (level > 1 && dr_lod_ring_max_sector(level - 1) <= alpha)
        level--;
    while (dr_lod_ring_max_sector(level) > alpha)
        level++;
    return level;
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
    /* Δl ≤ 2 Δp d / (s · max(w, h)), and Δl = R (1 − cos(α/2)). */
    double arg = 1.0 - 2.0 * desc->dp * d / (desc->radius * s * px);

    dr_lod r;
    if (arg <= -1.0) {
        /* Even a single point is within Δp of the projected disk. */
        r.alpha = two_pi;
        r.below_tolerance = 1;
    } else {
        r.alpha = 2.0 * acos(arg);
        r.below_tolerance = 0;
    }
    double n = ceil(two_pi / r.alpha);
    r.sectors = n < (double)(1 << 30) ? (int)n : (1 << 30);
    r.paper_level = (r.sectors + 3) / 4;
    r.edge_level = dr_lod_bound_keeping_level(r.alpha);
    r.bound_holds = desc->cap == 0 || r.edge_level <= desc->cap;
    r.level = desc->cap > 0 && r.edge_level > desc->cap ? desc->cap : r.edge_level;
    *out = r;
    return DR_OK;
}
