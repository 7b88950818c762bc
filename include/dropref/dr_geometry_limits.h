/* dr_geometry_limits.h — the one rule for the geometry dropref can trace.
 *
 * The scene loader applies it at load time (its messages add the JSON path
 * or the file, line and column) and dr_tracer_create applies it again to
 * whatever a caller hands the tracer directly (its messages add "droplet i"
 * or "mesh m: vertex v"): a droplet that loads is a droplet that renders.
 *
 * The limits come from the tracer. Embree culls with float bounding boxes,
 * so no coordinate may come near FLT_MAX; the exact ray–sphere solve squares
 * the radius in double, so the radius must not underflow when squared.
 */
#ifndef DROPREF_DR_GEOMETRY_LIMITS_H
#define DROPREF_DR_GEOMETRY_LIMITS_H

#include "dropref/dr_error.h"
#include "dropref/dr_types.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Largest |coordinate| (+ radius, for a droplet) anywhere in a scene. */
#define DR_COORDINATE_MAX 1e30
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
 * 1e30)", without a place. */
dr_status dr_vertex_check(const float p[3], dr_error *err);

#ifdef __cplusplus
}
#endif
#endif
