/* droplet_query.c — droplet queries: the user geometry's callbacks and the
 * depth-peeling K-buffer.
 *
 * Embree's float ray only drives the BVH traversal. The exact double ray,
 * the silhouette rule and the K-buffer travel in a dr_droplet_query whose
 * first member is the RTCIntersectContext handed to rtcIntersect1 /
 * rtcOccluded1: Embree passes that pointer back to the callbacks, which cast
 * it back. Everything lives on the caller's stack, so queries on one tracer
 * may run concurrently.
 *
 * No filter function is registered, neither on the geometry nor in the
 * context (rtcInitIntersectContext leaves context->filter NULL), so the
 * callbacks have no rtcFilterIntersection / rtcFilterOcclusion to invoke.
 */
#include "droplet_query.h"

#include <math.h>
#include <stdlib.h>

#include "frame.h"
#include "sphere.h"
#include "tracer_internal.h"

typedef struct dr_droplet_query {
    struct RTCIntersectContext base; /* must stay first (see above) */
    dr_vec3 origin, dir;      /* the exact ray */
    double tmin, tmax;
    double shift;             /* world parameter where the float ray starts */
    int hemisphere;           /* DR_SILHOUETTE_HEMISPHERE */
    int pole_is_axis;         /* DR_POLE_AXIS */
    dr_vec3 eye, axis;
    uint32_t exclude;         /* a droplet that takes no part (DR_NO_DROPLET) */
    int capacity;             /* K */
    int count;                /* hits held, ≤ K */
    dr_droplet_hit *hits;     /* the K-buffer: the caller's array, sorted */
} dr_droplet_query;

/* Embree's ray/hit packets are structures of arrays of N lanes (the layout
 * rtcore_ray.h spells out for C++ only): ray fields first, 12 lanes-rows of
 * 4 bytes, then the hit. */
static float *lane_f(void *packet, unsigned row, unsigned n, unsigned i)
{
    return (float *)packet + row * n + i;
}

static unsigned *lane_u(void *packet, unsigned row, unsigned n, unsigned i)
{
    return (unsigned *)packet + row * n + i;
}

enum { ROW_TFAR = 8, ROW_NG_X = 12, ROW_NG_Y, ROW_NG_Z, ROW_U, ROW_V,
       ROW_PRIM_ID, ROW_GEOM_ID, ROW_INST_ID };

/* The droplets of Embree primitive `prim`: members [first, end) of the
 * cluster order (droplet_clusters.c), or the droplet `prim` itself. */
static uint32_t member(const dr_droplet_set *set, size_t k)
{
    return set->order ? set->order[k] : (uint32_t)k;
}

static void members(const dr_droplet_set *set, unsigned prim, size_t *first, size_t *end)
{
    *first = (size_t)prim * set->cluster;
    *end = *first + set->cluster < set->count ? *first + set->cluster : set->count;
}

void dr_droplet_bounds(const struct RTCBoundsFunctionArguments *args)
{
    const dr_droplet_set *set = args->geometryUserPtr;
    size_t first, end;
    members(set, args->primID, &first, &end);
    dr_box box = dr_box_empty();
    for (size_t k = first; k < end; k++) {
        const dr_droplet *d = &set->items[member(set, k)];
        dr_vec3 lo = {d->center.x - d->radius, d->center.y - d->radius,
                      d->center.z - d->radius};
        dr_vec3 hi = {d->center.x + d->radius, d->center.y + d->radius,
                      d->center.z + d->radius};
        dr_box_add(&box, lo, hi);
    }
    *args->bounds_o = dr_frame_bounds(&set->frame, box.lo, box.hi);
}

/* The accepted front hit of droplet `index`, or 0. */
static int front_hit(const dr_droplet_query *q, const dr_droplet *d,
                     uint32_t index, dr_droplet_hit *hit)
{
    double t;
    if (index == q->exclude ||
        !dr_sphere_front_t(q->origin, q->dir, d->center, d->radius, &t))
        return 0;
    if (!(t >= q->tmin && t <= q->tmax))
        return 0;
    dr_sphere_project(q->origin, q->dir, t, d->center, d->radius, &hit->point,
                      &hit->normal);
    if (q->hemisphere) {
        /* (P − c)·pole ≥ 0 with P − c = r·normal; the pole's length does not
         * change the sign, so the eye pole needs no normalisation. */
        dr_vec3 pole = q->axis;
        if (!q->pole_is_axis) {
            pole.x = q->eye.x - d->center.x;
            pole.y = q->eye.y - d->center.y;
            pole.z = q->eye.z - d->center.z;
        }
        double side = hit->normal.x * pole.x + hit->normal.y * pole.y +
                      hit->normal.z * pole.z;
        if (!(side >= 0.0))
            return 0;
    }
    hit->t = t;
    hit->droplet = index;
    return 1;
}

static int hit_before(const dr_droplet_hit *a, const dr_droplet_hit *b)
{
    return a->t < b->t || (a->t == b->t && a->droplet < b->droplet);
}

/* Inserts into the sorted K-buffer; 0 when the hit is not among the K
 * nearest or the droplet is already held (a primitive reached twice). */
static int kbuffer_insert(dr_droplet_query *q, const dr_droplet_hit *hit)
{
    int full = q->count == q->capacity;
    if (full && !hit_before(hit, &q->hits[q->capacity - 1]))
        return 0;
    for (int k = 0; k < q->count; k++)
        if (q->hits[k].droplet == hit->droplet)
            return 0;
    int j = full ? q->capacity - 1 : q->count;
    while (j > 0 && hit_before(hit, &q->hits[j - 1])) {
        q->hits[j] = q->hits[j - 1];
        j--;
    }
    q->hits[j] = *hit;
    if (!full)
        q->count++;
    return 1;
}

void dr_droplet_intersect(const struct RTCIntersectFunctionNArguments *args)
{
    const dr_droplet_set *set = args->geometryUserPtr;
    dr_droplet_query *q = (dr_droplet_query *)(void *)args->context;
    size_t first, end;
    members(set, args->primID, &first, &end);
    unsigned n = args->N;
    void *packet = args->rayhit;
    /* The tracer only issues rtcIntersect1, so every valid lane carries the
     * one exact ray of the context; the K-buffer ignores a droplet it holds
     * already, so a lane seen twice cannot add it twice. */
    for (unsigned i = 0; i < n; i++) {
        if (args->valid[i] == 0)
            continue;
        int inserted = 0;
        for (size_t k = first; k < end; k++) {
            uint32_t index = member(set, k);
            dr_droplet_hit hit;
            if (front_hit(q, &set->items[index], index, &hit) && kbuffer_insert(q, &hit))
                inserted = 1;
        }
        if (!inserted || q->count < q->capacity)
            continue;
        /* K held: nothing beyond the K-th can enter, so shrink the float
         * ray to it (rounded up: a droplet tied at the K-th distance with a
         * smaller index must still be visited) and report the K-th as
         * Embree's hit. */
        const dr_droplet_hit *last = &q->hits[q->capacity - 1];
        float far = dr_float_up(last->t - q->shift);
        float *tfar = lane_f(packet, ROW_TFAR, n, i);
        if (far < 0.0f)
            far = 0.0f;
        if (far < *tfar)
            *tfar = far;
        *lane_f(packet, ROW_NG_X, n, i) = (float)last->normal.x;
        *lane_f(packet, ROW_NG_Y, n, i) = (float)last->normal.y;
        *lane_f(packet, ROW_NG_Z, n, i) = (float)last->normal.z;
        *lane_f(packet, ROW_U, n, i) = 0.0f;
        *lane_f(packet, ROW_V, n, i) = 0.0f;
        *lane_u(packet, ROW_PRIM_ID, n, i) = last->droplet;
        *lane_u(packet, ROW_GEOM_ID, n, i) = args->geomID;
        *lane_u(packet, ROW_INST_ID, n, i) = args->context->instID[0];
    }
}

void dr_droplet_occluded(const struct RTCOccludedFunctionNArguments *args)
{
    const dr_droplet_set *set = args->geometryUserPtr;
    const dr_droplet_query *q = (const dr_droplet_query *)(void *)args->context;
    size_t first, end;
    members(set, args->primID, &first, &end);
    unsigned n = args->N;
    for (unsigned i = 0; i < n; i++) {
        if (args->valid[i] == 0)
            continue;
        for (size_t k = first; k < end; k++) {
            uint32_t index = member(set, k);
            dr_droplet_hit hit;
            if (front_hit(q, &set->items[index], index, &hit)) {
                *lane_f(args->ray, ROW_TFAR, n, i) = -INFINITY; /* Embree's "occluded" */
                break;
            }
        }
    }
}

/* Fills the query and Embree's float ray; 0 when the ray cannot hit or is
 * refused (outside Embree's range: counted under `query`'s name). */
static int query_begin(const dr_tracer *tracer, const dr_ray *ray,
                       const dr_silhouette *sil, const char *query, dr_droplet_query *q,
                       struct RTCRay *float_ray)
{
    if (tracer->droplets.count == 0)
        return 0;
    dr_frame_ray_result fr = dr_frame_ray(&tracer->droplets.frame, ray, float_ray, &q->shift);
    if (fr == DR_FRAME_RAY_OUT_OF_RANGE)
        dr_trace_refuse_ray(tracer, query, ray);
    if (fr != DR_FRAME_RAY_READY)
        return 0;
    rtcInitIntersectContext(&q->base);
    q->origin = ray->origin;
    q->dir = ray->dir;
    q->tmin = ray->tmin;
    q->tmax = ray->tmax;
    q->hemisphere = sil != NULL && sil->mode == DR_SILHOUETTE_HEMISPHERE;
    q->pole_is_axis = sil != NULL && sil->pole == DR_POLE_AXIS;
    if (sil != NULL) {
        q->eye = sil->eye;
        q->axis = sil->axis;
    }
    q->exclude = DR_NO_DROPLET;
    q->capacity = 0;
    q->count = 0;
    q->hits = NULL;
    return 1;
}

int dr_tracer_droplet_layers(const dr_tracer *tracer, const dr_ray *ray,
                             const dr_silhouette *sil, int max_layers,
                             dr_droplet_hit *hits)
{
    dr_droplet_query q = {0};
    struct RTCRayHit rayhit;
    if (max_layers <= 0 || !query_begin(tracer, ray, sil, "droplet layers", &q, &rayhit.ray))
        return 0;
    q.capacity = max_layers;
    q.hits = hits;
    rayhit.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rayhit.hit.primID = RTC_INVALID_GEOMETRY_ID;
    rayhit.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(tracer->droplet_scene, &q.base, &rayhit);
    return q.count;
}

int dr_tracer_droplet_occluded(const dr_tracer *tracer, const dr_ray *ray,
                               const dr_silhouette *sil)
{
    dr_droplet_query q = {0};
    struct RTCRay float_ray;
    if (!query_begin(tracer, ray, sil, "droplet occlusion", &q, &float_ray))
        return 0;
    rtcOccluded1(tracer->droplet_scene, &q.base, &float_ray);
    return float_ray.tfar == -INFINITY;
}

int dr_tracer_droplet_nearest(const dr_tracer *tracer, const dr_ray *ray, uint32_t exclude,
                              dr_droplet_hit *hit)
{
    dr_droplet_query q = {0};
    struct RTCRayHit rayhit;
    if (!query_begin(tracer, ray, NULL, "nearest droplet", &q, &rayhit.ray))
        return 0;
    q.exclude = exclude;
    q.capacity = 1;
    q.hits = hit;
    rayhit.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rayhit.hit.primID = RTC_INVALID_GEOMETRY_ID;
    rayhit.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(tracer->droplet_scene, &q.base, &rayhit);
    return q.count;
}

int dr_tracer_droplet_blocked(const dr_tracer *tracer, const dr_ray *ray, uint32_t exclude)
{
    dr_droplet_query q = {0};
    struct RTCRay float_ray;
    if (!query_begin(tracer, ray, NULL, "droplet shadow", &q, &float_ray))
        return 0;
    q.exclude = exclude;
    rtcOccluded1(tracer->droplet_scene, &q.base, &float_ray);
    return float_ray.tfar == -INFINITY;
}

/* The point query's state: the candidates found so far. */
typedef struct near_query {
    const dr_droplet_set *set;
    dr_vec3 point;
    double scale;
    uint32_t *out;
    size_t capacity, count;
} near_query;

static bool near_callback(struct RTCPointQueryFunctionArguments *args)
{
    near_query *q = args->userPtr;
    size_t first, end;
    members(q->set, args->primID, &first, &end);
    for (size_t k = first; k < end; k++) {
        uint32_t index = member(q->set, k);
        const dr_droplet *d = &q->set->items[index];
        double dx = q->point.x - d->center.x, dy = q->point.y - d->center.y,
               dz = q->point.z - d->center.z;
        double reach = q->scale * d->radius;
        if (dx * dx + dy * dy + dz * dz <= reach * reach) {
            if (q->count < q->capacity)
                q->out[q->count] = index;
            q->count++;
        }
    }
    return false; /* the query radius stays as it is */
}

static int index_less(const void *a, const void *b)
{
    uint32_t x = *(const uint32_t *)a, y = *(const uint32_t *)b;
    return (x > y) - (x < y);
}

size_t dr_tracer_droplets_near(const dr_tracer *tracer, dr_vec3 point, double scale,
                               double max_radius, uint32_t *out, size_t capacity)
{
    const dr_droplet_set *set = &tracer->droplets;
    if (set->count == 0 || !(scale > 0.0))
        return 0;
    near_query q = {set, point, scale, out, capacity, 0};
    struct RTCPointQuery pq;
    float f[3];
    dr_frame_point(&set->frame, point, f);
    pq.x = f[0];
    pq.y = f[1];
    pq.z = f[2];
    pq.time = 0.0f;
    /* Rounded up and padded as the boxes are (frame.h): the float query
     * sphere holds every box the exact test can accept. */
    pq.radius = dr_float_up(scale * max_radius + 4.0 * set->frame.pad +
                            1e-6 * (fabs(point.x - set->frame.offset.x) +
                                    fabs(point.y - set->frame.offset.y) +
                                    fabs(point.z - set->frame.offset.z)));
    /* PointQueryK<1>::valid() (dr_geometry_limits.h); a radius of +inf
     * stays within it (it only widens the search). */
    if (!dr_embree_in_range(pq.x) || !dr_embree_in_range(pq.y) || !dr_embree_in_range(pq.z) ||
        !(pq.radius >= 0.0f)) {
        dr_trace_refuse_point(tracer, point, scale * max_radius);
        return 0;
    }
    struct RTCPointQueryContext context;
    rtcInitPointQueryContext(&context);
    rtcPointQuery(tracer->droplet_scene, &pq, &context, near_callback, &q);
    size_t kept = q.count < capacity ? q.count : capacity;
    /* Embree's traversal order is not an index order: sort, so that a sum
     * over the candidates is the same whatever the BVH. */
    if (kept > 1)
        qsort(out, kept, sizeof *out, index_less);
    return q.count;
}
