/* frame.c — the float frame of one Embree scene (see frame.h for why). */
#include "frame.h"

#include <float.h>
#include <math.h>

#include "dropref/dr_geometry_limits.h"

dr_box dr_box_empty(void)
{
    dr_box box = {{INFINITY, INFINITY, INFINITY}, {-INFINITY, -INFINITY, -INFINITY}};
    return box;
}

void dr_box_add(dr_box *box, dr_vec3 lo, dr_vec3 hi)
{
    box->lo.x = fmin(box->lo.x, lo.x);
    box->lo.y = fmin(box->lo.y, lo.y);
    box->lo.z = fmin(box->lo.z, lo.z);
    box->hi.x = fmax(box->hi.x, hi.x);
    box->hi.y = fmax(box->hi.y, hi.y);
    box->hi.z = fmax(box->hi.z, hi.z);
}

dr_frame dr_frame_from_box(dr_box box)
{
    dr_frame frame = {0};
    if (!(box.lo.x <= box.hi.x && box.lo.y <= box.hi.y && box.lo.z <= box.hi.z)) {
        frame.empty = 1;
        return frame;
    }
    /* Half the difference, not (hi + lo)/2 alone, to stay finite for any
     * box the create-time checks allow (|coordinates| ≤ DR_COORDINATE_MAX). */
    frame.offset.x = box.lo.x + 0.5 * (box.hi.x - box.lo.x);
    frame.offset.y = box.lo.y + 0.5 * (box.hi.y - box.lo.y);
    frame.offset.z = box.lo.z + 0.5 * (box.hi.z - box.lo.z);
    double extent = 0.5 * fmax(box.hi.x - box.lo.x,
                               fmax(box.hi.y - box.lo.y, box.hi.z - box.lo.z));
    double magnitude = fmax(fmax(fmax(fabs(box.lo.x), fabs(box.hi.x)),
                                 fmax(fabs(box.lo.y), fabs(box.hi.y))),
                            fmax(fabs(box.lo.z), fabs(box.hi.z)));
    /* 2^-18·E is 8× the float ray's worst deviation (frame.h). 2^-50 of the
     * largest world coordinate (4 ulp) covers the double rounding of the
     * world boxes themselves when the scene sits far from the world origin;
     * DBL_MIN keeps a scene of one point from having no pad at all. */
    frame.pad = fmax(fmax(ldexp(extent, -18), ldexp(magnitude, -50)), DBL_MIN);
    frame.lo.x = box.lo.x - frame.pad;
    frame.lo.y = box.lo.y - frame.pad;
    frame.lo.z = box.lo.z - frame.pad;
    frame.hi.x = box.hi.x + frame.pad;
    frame.hi.y = box.hi.y + frame.pad;
    frame.hi.z = box.hi.z + frame.pad;
    return frame;
}

float dr_float_down(double x)
{
    float f = (float)x;
    if ((double)f > x)
        f = nextafterf(f, -INFINITY);
    return f;
}

float dr_float_up(double x)
{
    float f = (float)x;
    if ((double)f < x)
        f = nextafterf(f, INFINITY);
    return f;
}

struct RTCBounds dr_frame_bounds(const dr_frame *frame, dr_vec3 lo, dr_vec3 hi)
{
    struct RTCBounds b;
    b.lower_x = dr_float_down(lo.x - frame->offset.x - frame->pad);
    b.lower_y = dr_float_down(lo.y - frame->offset.y - frame->pad);
    b.lower_z = dr_float_down(lo.z - frame->offset.z - frame->pad);
    b.align0 = 0.0f;
    b.upper_x = dr_float_up(hi.x - frame->offset.x + frame->pad);
    b.upper_y = dr_float_up(hi.y - frame->offset.y + frame->pad);
    b.upper_z = dr_float_up(hi.z - frame->offset.z + frame->pad);
    b.align1 = 0.0f;
    return b;
}

void dr_frame_point(const dr_frame *frame, dr_vec3 p, float out[3])
{
    out[0] = (float)(p.x - frame->offset.x);
    out[1] = (float)(p.y - frame->offset.y);
    out[2] = (float)(p.z - frame->offset.z);
}

/* Clips [*t0, *t1] to the slab lo ≤ o + t·d ≤ hi of one axis; 0 if empty. */
static int clip_slab(double o, double d, double lo, double hi, double *t0,
                     double *t1)
{
    if (d == 0.0)
        return o >= lo && o <= hi;
    double a = (lo - o) / d;
    double b = (hi - o) / d;
    if (a > b) {
        double swap = a;
        a = b;
        b = swap;
    }
    if (a > *t0)
        *t0 = a;
    if (b < *t1)
        *t1 = b;
    return *t0 <= *t1;
}

int dr_embree_in_range(float x)
{
    /* Embree compares in float against FLT_LARGE = 1.844E18f, the float
     * nearest 1.844e18, which is what the cast below gives too. */
    return fabsf(x) <= (float)DR_EMBREE_FLT_LARGE;
}

/* RayK<1>::valid() of Embree 3.13 (dr_geometry_limits.h), plus the
 * tnear ≥ 0 that rtcIntersect1 and rtcOccluded1 assert beside it. */
static int embree_accepts(const struct RTCRay *r)
{
    return dr_embree_in_range(r->org_x) && dr_embree_in_range(r->org_y) &&
           dr_embree_in_range(r->org_z) && dr_embree_in_range(r->dir_x) &&
           dr_embree_in_range(r->dir_y) && dr_embree_in_range(r->dir_z) && r->tnear >= 0.0f &&
           !isnan(r->tfar);
}

dr_frame_ray_result dr_frame_ray(const dr_frame *frame, const dr_ray *ray, struct RTCRay *out,
                                 double *shift)
{
    if (frame->empty)
        return DR_FRAME_RAY_MISSES;
    double t0 = ray->tmin, t1 = ray->tmax;
    if (!(t0 <= t1))
        return DR_FRAME_RAY_MISSES;
    if (!clip_slab(ray->origin.x, ray->dir.x, frame->lo.x, frame->hi.x, &t0, &t1) ||
        !clip_slab(ray->origin.y, ray->dir.y, frame->lo.y, frame->hi.y, &t0, &t1) ||
        !clip_slab(ray->origin.z, ray->dir.z, frame->lo.z, frame->hi.z, &t0, &t1))
        return DR_FRAME_RAY_MISSES;
    /* Start one pad early and end one pad late: a hit the exact ray has
     * just inside [tmin, tmax] may sit just outside it for the float ray.
     * Whatever the float ray finds beyond the exact segment, the double
     * tests reject. */
    double start = t0 - frame->pad;
    *shift = start;
    out->org_x = (float)(ray->origin.x + start * ray->dir.x - frame->offset.x);
    out->org_y = (float)(ray->origin.y + start * ray->dir.y - frame->offset.y);
    out->org_z = (float)(ray->origin.z + start * ray->dir.z - frame->offset.z);
    out->tnear = 0.0f;
    out->dir_x = (float)ray->dir.x;
    out->dir_y = (float)ray->dir.y;
    out->dir_z = (float)ray->dir.z;
    out->time = 0.0f;
    out->tfar = dr_float_up(t1 - start + frame->pad);
    out->mask = 0xFFFFFFFFu;
    out->id = 0;
    out->flags = 0;
    return embree_accepts(out) ? DR_FRAME_RAY_READY : DR_FRAME_RAY_OUT_OF_RANGE;
}
