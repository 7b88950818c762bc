/* droplet_geometry.c — the droplets as one Embree user geometry.
 *
 * Embree silently drops a user primitive whose bounds are invalid (NaN,
 * inverted): a droplet would vanish from every image without a word. So
 * every droplet is checked here, before Embree sees it, and a bad one fails
 * the whole tracer with its index (the scene loader applies the same rule
 * at load time, so a loaded scene never fails here).
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "dropref/dr_geometry_limits.h"
#include "droplet_clusters.h"
#include "droplet_query.h"
#include "embree_status.h"
#include "tracer_internal.h"

/* The rule of dr_geometry_limits.h, the one the scene loader applies. */
static dr_status check_droplet(const dr_droplet *d, size_t index, dr_error *err)
{
    dr_status status = dr_droplet_check(d, NULL, err);
    if (status != DR_OK)
        dr_error_prefix(err, "droplet %zu", index);
    return status;
}

dr_status dr_trace_add_droplets(dr_tracer *tracer, const dr_tracer_desc *desc,
                                dr_error *err)
{
    dr_droplet_set *set = &tracer->droplets;
    size_t count = desc->droplet_count;
    if (count == 0) {
        set->frame.empty = 1;
        return DR_OK;
    }
    if (desc->droplets == NULL)
        return dr_error_set(err, DR_ERR_INVALID,
                            "droplets: NULL with droplet_count %zu", count);
    if (desc->cluster < 0 || desc->cluster > DR_TRACE_MAX_CLUSTER)
        return dr_error_set(err, DR_ERR_INVALID, "cluster: %d droplets per primitive (0 .. %d)",
                            desc->cluster, DR_TRACE_MAX_CLUSTER);
    if (count >= (size_t)RTC_INVALID_GEOMETRY_ID)
        return dr_error_set(err, DR_ERR_INVALID,
                            "droplet_count %zu exceeds Embree's primitive count "
                            "limit %u", count, RTC_INVALID_GEOMETRY_ID - 1u);
    dr_box box = dr_box_empty();
    for (size_t i = 0; i < count; i++) {
        const dr_droplet *d = &desc->droplets[i];
        dr_status status = check_droplet(d, i, err);
        if (status != DR_OK)
            return status;
        dr_vec3 lo = {d->center.x - d->radius, d->center.y - d->radius,
                      d->center.z - d->radius};
        dr_vec3 hi = {d->center.x + d->radius, d->center.y + d->radius,
                      d->center.z + d->radius};
        dr_box_add(&box, lo, hi);
    }
    if (desc->borrow_droplets) {
        set->items = desc->droplets;
    } else {
        set->owned = malloc(count * sizeof *set->owned);
        if (set->owned == NULL)
            return dr_error_set(err, DR_ERR_NOMEM, "droplets: cannot allocate %zu copies",
                                count);
        memcpy(set->owned, desc->droplets, count * sizeof *set->owned);
        set->items = set->owned;
    }
    set->count = count;
    set->frame = dr_frame_from_box(box);
    set->cluster = desc->cluster ? (unsigned)desc->cluster : DR_TRACE_DEFAULT_CLUSTER;
    set->primitives = (count + set->cluster - 1) / set->cluster;
    if (set->cluster > 1 &&
        !(set->order = dr_droplet_cluster_order(set->items, count, box.lo, box.hi)))
        return dr_error_set(err, DR_ERR_NOMEM, "droplets: cannot allocate the cluster order of %zu",
                            count);

    RTCGeometry geometry = rtcNewGeometry(tracer->device, RTC_GEOMETRY_TYPE_USER);
    if (geometry == NULL)
        return dr_trace_check_embree(tracer, "droplets: rtcNewGeometry", err);
    rtcSetGeometryUserPrimitiveCount(geometry, (unsigned)set->primitives);
    rtcSetGeometryUserData(geometry, set);
    rtcSetGeometryBoundsFunction(geometry, dr_droplet_bounds, set);
    rtcSetGeometryIntersectFunction(geometry, dr_droplet_intersect);
    rtcSetGeometryOccludedFunction(geometry, dr_droplet_occluded);
    rtcSetGeometryBuildQuality(geometry, dr_trace_build_quality(desc->build_quality));
    rtcCommitGeometry(geometry);
    rtcAttachGeometryByID(tracer->droplet_scene, geometry, 0);
    rtcReleaseGeometry(geometry);
    return dr_trace_check_embree(tracer, "droplets: user geometry", err);
}

void dr_trace_free_droplets(dr_droplet_set *set)
{
    free(set->owned);
    set->owned = NULL;
    free(set->order);
    set->order = NULL;
    set->items = NULL;
    set->count = 0;
}
