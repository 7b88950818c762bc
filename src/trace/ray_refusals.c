/* ray_refusals.c — the queries the tracer refused instead of handing Embree
 * a ray or point query outside its valid range (dr_geometry_limits.h), and
 * dr_tracer_check_rays, which turns them into a status.
 *
 * The queries return hit counts on the hot path and run on any number of
 * threads at once, so a refused one answers "no hit" and is counted here;
 * the renderers check the count once their rows are done. */
#include <inttypes.h>
#include <math.h>
#include <stdio.h>

#include "dropref/dr_geometry_limits.h"
#include "tracer_internal.h"

/* The log is written through a const tracer: queries take one, and the
 * tracer object itself is never const (dr_tracer_create allocates it). */
static dr_refusal_log *log_of(const dr_tracer *tracer)
{
    return (dr_refusal_log *)(uintptr_t)&tracer->refusals;
}

static void refuse(const dr_tracer *tracer, const char *query, dr_vec3 origin, dr_vec3 dir,
                   double radius)
{
    dr_refusal_log *log = log_of(tracer);
    atomic_fetch_add(&log->count, 1ull);
    if (atomic_flag_test_and_set(&log->claimed))
        return;
    log->query = query;
    log->origin = origin;
    log->dir = dir;
    log->radius = radius;
    atomic_store_explicit(&log->recorded, 1, memory_order_release);
}

void dr_trace_refuse_ray(const dr_tracer *tracer, const char *query, const dr_ray *ray)
{
    refuse(tracer, query, ray->origin, ray->dir, NAN);
}

void dr_trace_refuse_point(const dr_tracer *tracer, dr_vec3 point, double radius)
{
    dr_vec3 none = {NAN, NAN, NAN};
    refuse(tracer, "point query", point, none, radius);
}

dr_status dr_tracer_check_rays(const dr_tracer *tracer, dr_error *err)
{
    dr_refusal_log *log = log_of(tracer);
    unsigned long long count = atomic_load(&log->count);
    if (count == 0)
        return DR_OK;
    char first[384] = "";
    if (atomic_load_explicit(&log->recorded, memory_order_acquire)) {
        const dr_vec3 o = log->origin, d = log->dir;
        if (!isnan(log->radius))
            snprintf(first, sizeof first, "; %s: a %s at (%.17g, %.17g, %.17g) of radius %.17g",
                     count == 1 ? "it is" : "the first is", log->query, o.x, o.y, o.z,
                     log->radius);
        else
            snprintf(first, sizeof first,
                     "; %s: a %s ray from (%.17g, %.17g, %.17g) along (%.17g, %.17g, %.17g)",
                     count == 1 ? "it is" : "the first is", log->query, o.x, o.y, o.z, d.x,
                     d.y, d.z);
    }
    return dr_error_set(err, DR_ERR_INVALID,
                        "%llu %s not traced, being outside Embree's float range (|coordinate| "
                        "<= %g in the tracer's frame, dr_geometry_limits.h)%s",
                        count, count == 1 ? "query was" : "queries were", DR_EMBREE_FLT_LARGE,
                        first);
}
