/* lod.h — kernels of docs/model.md §2: the LOD sector formula's ratio, the
 * outer-ring sector, the bound-keeping level and the levels a tessellation
 * control shader emits (C: src/optics/lod.c, src/scene/droplet_lod.c;
 * GLSL: the kernels, and dr_lod_compute in optics.glsl).
 *
 * The angle α itself is each side's own: C takes α = 2 acos(1 − q), GLSL
 * the same angle as 4 asin(sqrt(q / 2)), which does not lose the digits of
 * a small q to the 1 − q in float. */
#ifndef DROPREF_KERNELS_LOD_H
#define DROPREF_KERNELS_LOD_H

#include "lang.h"

/* The eye's distance to a sphere's outline, the tangent length
 * sqrt((|E − C| − R)(|E − C| + R)) (model.md §2 "droplet LOD level"), 0 for
 * an eye inside or on the sphere. */
DRK_FN drk_real drk_lod_outline_distance(drk_real centre_distance, drk_real radius)
{
    return sqrt(drk_max((centre_distance - radius) * (centre_distance + radius), 0.0));
}

/* **LOD sector formula**, its ratio: Δl ≤ 2 Δp d / (s · max(w, h)) and
 * Δl = R (1 − cos(α/2)), so 1 − cos(α/2) = q = 2 Δp d / (R s max(w, h));
 * q ≥ 2: the projected diameter is within Δp (below tolerance). px is
 * max(w, h) in pixels, s max(P[0][0], P[1][1]), d 1 orthographic. */
DRK_FN drk_real drk_lod_q(drk_real radius, drk_real d, drk_real s, drk_real px, drk_real dp)
{
    return 2.0 * dp * d / (radius * s * px);
}

/* **Outer-ring sector**: the widest central angle between consecutive
 * vertices of the outer ring of a quad with `level` segments per edge. The
 * ring is the boundary of [−1,1]²; its vertices sit at spacing 2/L along
 * each edge and map radially to the circle, so a vertex (1, s) lands at
 * angle atan(s). The gaps are widest at the edge midpoint: for even L a
 * vertex sits there and the widest gap is [0, 2/L]; for odd L the midpoint
 * falls between two vertices, ±1/L. */
DRK_FN drk_real drk_lod_ring_max_sector(int level)
{
    if (level < 1)
        return DR_TWO_PI;
    if (level % 2 == 0)
        return drk_atan(2.0 / DRK_REAL(level));
    return 2.0 * drk_atan(1.0 / DRK_REAL(level));
}

/* **Bound-keeping level**: the smallest level ≥ 1 whose outer-ring sector is
 * ≤ alpha. */
DRK_FN int drk_lod_bound_keeping_level(drk_real alpha)
{
    if (!(alpha > 0.0))
        return 1 << 30; /* defensive: no finite level keeps a zero angle */
    if (alpha >= drk_lod_ring_max_sector(1))
        return 1;
    /* ring_max_sector(L) ≈ 2/L, and decreases with L (odd and even levels
     * interleave monotonically: 2 atan(1/L) > atan(2/(L+1)) > 2 atan(1/(L+2))),
     * so start from the estimate 2/tan α — exact for even L, within
     * tan(α/2) < 1 of the odd one — and step to the smallest level that
     * fits: two steps at most; the bound keeps a broken driver from
     * spinning. */
    drk_real estimate = 2.0 / tan(alpha);
    if (estimate > DRK_REAL(1 << 29))
        return 1 << 30; /* far beyond any GL cap */
    int level = estimate > 1.0 ? DRK_INT(estimate) : 1;
    for (int i = 0; i < 64 && level > 1 && drk_lod_ring_max_sector(level - 1) <= alpha; i++)
        level--;
    for (int i = 0; i < 64 && drk_lod_ring_max_sector(level) > alpha; i++)
        level++;
    return level;
}

DRK_STRUCT(drk_lod)
    drk_real alpha;       /* largest sector angle keeping the error ≤ Δp, (0, 2π] */
    int sectors;          /* N = ceil(2π / α) */
    bool below_tolerance; /* the projected diameter is ≤ Δp: α = 2π */
    int paper_level;      /* the paper's edge level ceil(N / 4) */
    int edge_level;       /* the bound-keeping level */
    int level;            /* edge_level capped: what a TCS emits */
    bool bound_holds;     /* edge_level ≤ cap (always with cap 0) */
DRK_END(drk_lod)

/* The LOD sector formula's counts and levels from its angle α; cap is
 * GL_MAX_TESS_GEN_LEVEL, 0 for none. */
DRK_FN drk_lod drk_lod_levels(drk_real alpha, bool below_tolerance, int cap)
{
    drk_lod r;
    r.alpha = alpha;
    r.below_tolerance = below_tolerance;
    drk_real n = ceil(DR_TWO_PI / alpha);
    r.sectors = n < DRK_REAL(1 << 30) ? DRK_INT(n) : (1 << 30);
    r.paper_level = (r.sectors + 3) / 4;
    r.edge_level = drk_lod_bound_keeping_level(alpha);
    r.bound_holds = cap == 0 || r.edge_level <= cap;
    r.level = cap > 0 && r.edge_level > cap ? cap : r.edge_level;
    return r;
}

#endif
