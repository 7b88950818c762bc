/* frame.h — the float frame in which Embree sees one scene.
 *
 * Embree stores boxes and rays in float. Two things keep the float world from
 * losing a hit that the exact double ray has:
 *
 *  1. Embree's coordinates are world − offset, the offset being the centre of
 *     the scene's box, so float rounding is relative to the scene's extent E
 *     and not to where the scene sits in the world.
 *  2. The float ray starts where the exact ray enters the scene's padded box
 *     (a double slab test), so its origin is within ~E of Embree's origin
 *     however far away the caller's origin is.
 *
 * Then the float ray deviates from the exact one by less than ~2^-21·E inside
 * the box, and every primitive box is padded by pad = 2^-18·E: the float ray
 * always passes through the box of a primitive that the exact ray hits.
 *
 * The same two steps keep Embree's coordinates within its valid range
 * (DR_EMBREE_FLT_LARGE, dr_geometry_limits.h): a box within the geometry
 * rule has every Embree coordinate below E + pad ≤ DR_COORDINATE_MAX·(1 +
 * 2^-18), and a float ray starts on the padded box. A ray that still falls
 * outside it (a caller's origin far away or not finite, a direction that is
 * not unit) is refused before Embree sees it, never handed over.
 */
#ifndef DROPREF_TRACE_FRAME_H
#define DROPREF_TRACE_FRAME_H

#include <embree3/rtcore.h>

#include "dropref/dr_trace.h"

typedef struct dr_frame {
    int empty;      /* nothing in the scene: every ray misses */
    dr_vec3 offset; /* world point that is Embree's origin */
    dr_vec3 lo, hi; /* the padded content box, world coordinates */
    double pad;     /* added to every primitive box, world units */
} dr_frame;

/* A growing box; start with dr_box_empty(). */
typedef struct dr_box {
    dr_vec3 lo, hi;
} dr_box;

dr_box dr_box_empty(void);
void dr_box_add(dr_box *box, dr_vec3 lo, dr_vec3 hi);

/* The frame of a content box (empty when lo > hi). */
dr_frame dr_frame_from_box(dr_box box);

/* Rounding of a double to the float just below / above it. */
float dr_float_down(double x);
float dr_float_up(double x);

/* Float box of a world box [lo, hi], in Embree's coordinates, padded by the
 * frame's pad and rounded outward. */
struct RTCBounds dr_frame_bounds(const dr_frame *frame, dr_vec3 lo, dr_vec3 hi);

/* A world point to Embree's coordinates, rounded to nearest. */
void dr_frame_point(const dr_frame *frame, dr_vec3 p, float out[3]);

/* What dr_frame_ray made of an exact ray. */
typedef enum dr_frame_ray_result {
    DR_FRAME_RAY_MISSES = 0, /* the segment misses the padded box: no hit */
    DR_FRAME_RAY_READY = 1,  /* *out is a ray Embree accepts */
    /* the float ray would leave Embree's valid range (RayK<1>::valid(),
     * dr_geometry_limits.h): it must not be traced */
    DR_FRAME_RAY_OUT_OF_RANGE = -1
} dr_frame_ray_result;

/* Sets up Embree's float ray for the exact ray. On DR_FRAME_RAY_READY
 * *shift is the world ray parameter at which the float ray starts: a
 * float-ray distance s' corresponds to the world parameter shift + s'. */
dr_frame_ray_result dr_frame_ray(const dr_frame *frame, const dr_ray *ray, struct RTCRay *out,
                                 double *shift);

/* 1 when |x| ≤ DR_EMBREE_FLT_LARGE as Embree compares it (in float); 0 for
 * anything larger, infinite or NaN. */
int dr_embree_in_range(float x);

#endif
