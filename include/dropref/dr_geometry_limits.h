/* dr_geometry_limits.h — the one rule for the geometry dropref can trace.
 *
 * The scene loader applies it at load time (its messages add the JSON path
 * or the file, line and column) and dr_tracer_create applies it again to
 * whatever a caller hands the tracer directly (its messages add "droplet i"
 * or "mesh m: vertex v"): a droplet that loads is a droplet that renders.
 *
 * The limits come from the tracer. Embree 3.13 works in float and takes a
 * coordinate only within FLT_LARGE = 1.844E18f of its origin (Embree's
 * common/math/constants.h: "we consider floating point numbers in that range
 * as valid input numbers"):
 *
 *   - a ray (RayK<1>::valid(), kernels/common/ray.h): |org.x|, |org.y|,
 *     |org.z|, |dir.x|, |dir.y|, |dir.z| <= FLT_LARGE and tnear, tfar not
 *     NaN; rtcIntersect1 and rtcOccluded1 assert it and tnear >= 0
 *     (kernels/bvh/bvh_intersector1.cpp), and Debian's Embree keeps its
 *     assertions: an invalid ray aborts the process;
 *   - a point query (PointQueryK<1>::valid(), kernels/common/point_query.h):
 *     |p.x|, |p.y|, |p.z| <= FLT_LARGE and radius >= 0;
 *   - a primitive's bounds (isvalid(BBox3fa), common/math/bbox.h, which
 *     AccelSet::buildBounds and TriangleMesh::buildBounds apply):
 *     -FLT_LARGE < lower and upper < FLT_LARGE, else Embree silently leaves
 *     the primitive out of its BVH.
 *
 * The tracer hands Embree world − offset, the offset being the centre of
 * the scene's box (src/trace/frame.h). When every droplet has
 * max(|x|, |y|, |z|) + r <= L and every vertex |x| <= L, that box lies in
 * [-L, L]^3, so a primitive's bounds are within L + pad of the offset, pad
 * <= 2^-18 L being the tracer's padding; a float ray starts on the padded
 * box, one pad before it, so |org| <= L + 2 pad plus the rounding of that
 * start point (a few 2^-53 of |origin| + the distance to the box, both
 * within a few L as the eye is bound by L too). Embree's range therefore holds when L (1 + 2^-16) <
 * FLT_LARGE, i.e. L < 1.8439e18: DR_COORDINATE_MAX = 1e18 keeps a factor 1.8
 * to spare. Every ray and point query is checked against the range again
 * before it reaches Embree, and one outside it is refused (counted by the
 * tracer, reported by dr_tracer_check_rays), never handed over.
 *
 * The exact ray–sphere solve squares the radius in double, so the radius
 * must not underflow when squared.
 */
#ifndef DROPREF_DR_GEOMETRY_LIMITS_H
#define DROPREF_DR_GEOMETRY_LIMITS_H

#include "dropref/dr_error.h"
#include "dropref/dr_types.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Embree 3.13's FLT_LARGE: the largest |float coordinate| it accepts. */
#define DR_EMBREE_FLT_LARGE 1.844e18
/* Largest |coordinate| (+ radius, for a droplet) anywhere in a scene (see
 * above for why it sits below DR_EMBREE_FLT_LARGE). */
#define DR_COORDINATE_MAX 1e18
/* Smallest droplet radius (its square, 1e-300, is still a normal double). */
#define DR_RADIUS_MIN 1e-150

/* Which part of a droplet broke the rule (for callers that point at it). */
typedef enum dr_droplet_part {
    DR_DROPLET_X = 0,
    DR_DROPLET_Y = 1,
    DR_DROPLET_Z = 2,
    DR_DROPLET_RADIUS = 3
} dr_droplet_part;

/* DR_OK when the centre is finite, the radius is finite and in
 * [DR_RADIUS_MIN, ...) and max(|x|, |y|, |z|) + radius <= DR_COORDINATE_MAX.
 * Otherwise DR_ERR_INVALID with a message that says what is wrong but not
 * where (the caller prefixes its place), e.g.
 *     "radius 1e-200 is below 1e-150 (its square underflows double precision)"
 * and *part (may be NULL) set to the offending part. */
dr_status dr_droplet_check(const dr_droplet *d, dr_droplet_part *part, dr_error *err);

/* DR_OK when all three coordinates are finite with |x| <= DR_COORDINATE_MAX;
 * otherwise DR_ERR_INVALID, "coordinate 1 is inf (must be finite, |x| <=
 * 1e+18)", without a place. */
dr_status dr_vertex_check(const float p[3], dr_error *err);

#ifdef __cplusplus
}
#endif
#endif
