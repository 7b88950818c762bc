/* tracer.c — the dr_tracer object: Embree device, scenes, statistics. The
 * geometry files it calls (droplet_geometry.c, mesh_geometry.c) report
 * Embree's errors through embree_status.c, never back through this file. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base_clock.h"
#include "base_progress.h"
#include "embree_status.h"
#include "scene_commit.h"
#include "tracer_internal.h"

/* Embree reports every allocation (bytes > 0) and release (bytes < 0) here,
 * possibly from several build threads at once. */
static bool monitor_memory(void *user, ssize_t bytes, bool post)
{
    dr_embree_log *log = user;
    (void)post;
    long long now = atomic_fetch_add(&log->bytes, (long long)bytes) + (long long)bytes;
    long long peak = atomic_load(&log->peak_bytes);
    while (now > peak && !atomic_compare_exchange_weak(&log->peak_bytes, &peak, now)) {
    }
    return true; /* never refuse an allocation */
}

/* Keeps the first error Embree reports; later ones usually follow from it. */
static void record_error(void *user, enum RTCError code, const char *message)
{
    dr_embree_log *log = user;
    if (atomic_flag_test_and_set(&log->error_claimed))
        return;
    log->error_code = (int)code;
    snprintf(log->error_message, sizeof log->error_message, "%s",
             message != NULL ? message : "(no message)");
}

static dr_status new_scene(dr_tracer *tracer, const dr_tracer_desc *desc,
                           RTCScene *scene, const char *what, dr_error *err)
{
    *scene = rtcNewScene(tracer->device);
    if (*scene == NULL)
        return dr_trace_check_embree(tracer, what, err);
    rtcSetSceneBuildQuality(*scene, dr_trace_build_quality(desc->build_quality));
    if (desc->compact)
        rtcSetSceneFlags(*scene, RTC_SCENE_FLAG_COMPACT);
    return dr_trace_check_embree(tracer, what, err);
}

static dr_status create_tracer(dr_tracer *tracer, const dr_tracer_desc *desc,
                               dr_error *err)
{
    if ((unsigned)desc->build_quality > (unsigned)DR_BUILD_QUALITY_HIGH)
        return dr_error_set(err, DR_ERR_INVALID, "build_quality: unknown value %d",
                            (int)desc->build_quality);
    tracer->device = rtcNewDevice(desc->embree_config != NULL ? desc->embree_config : "");
    if (tracer->device == NULL) {
        enum RTCError code = rtcGetDeviceError(NULL);
        return dr_error_set(err, DR_ERR_BACKEND,
                            "rtcNewDevice(\"%s\"): Embree %s",
                            desc->embree_config != NULL ? desc->embree_config : "",
                            dr_trace_embree_error_name((int)code));
    }
    rtcSetDeviceErrorFunction(tracer->device, record_error, &tracer->log);
    rtcSetDeviceMemoryMonitorFunction(tracer->device, monitor_memory, &tracer->log);

    dr_status status = new_scene(tracer, desc, &tracer->droplet_scene, "droplet scene", err);
    if (status == DR_OK)
        status = new_scene(tracer, desc, &tracer->mesh_scene, "mesh scene", err);
    if (status != DR_OK)
        return status;

    /* Each scene's step: its checks and copies, then Embree's build. */
    base_progress step;
    base_progress_begin(&step, desc->progress, desc->progress_user, DR_PROGRESS_DROPLET_BVH,
                        "building the BVH of %zu droplets", desc->droplet_count);
    status = dr_trace_add_droplets(tracer, desc, err);
    double build = 0.0, start = base_clock_seconds();
    if (status == DR_OK) {
        dr_trace_commit(tracer->droplet_scene, &step);
        status = dr_trace_check_embree(tracer, "droplet BVH build", err);
    }
    build += base_clock_seconds() - start;
    base_progress_end(&step, status == DR_OK);
    if (status != DR_OK)
        return status;

    base_progress_begin(&step, desc->progress, desc->progress_user, DR_PROGRESS_MESH_BVH,
                        "building the BVH of %zu meshes", desc->mesh_count);
    status = dr_trace_add_meshes(tracer, desc, err);
    start = base_clock_seconds();
    if (status == DR_OK) {
        dr_trace_commit(tracer->mesh_scene, &step);
        status = dr_trace_check_embree(tracer, "mesh BVH build", err);
    }
    tracer->build_seconds = build + (base_clock_seconds() - start);
    base_progress_end(&step, status == DR_OK);
    return status;
}

dr_status dr_tracer_create(const dr_tracer_desc *desc, dr_tracer **out, dr_error *err)
{
    if (out == NULL)
        return dr_error_set(err, DR_ERR_INVALID, "dr_tracer_create: out is NULL");
    *out = NULL;
    if (desc == NULL)
        return dr_error_set(err, DR_ERR_INVALID, "dr_tracer_create: desc is NULL");
    dr_tracer *tracer = calloc(1, sizeof *tracer);
    if (tracer == NULL)
        return dr_error_set(err, DR_ERR_NOMEM, "dr_tracer_create: out of memory");
    atomic_init(&tracer->log.bytes, 0);
    atomic_init(&tracer->log.peak_bytes, 0);
    atomic_flag_clear(&tracer->log.error_claimed);
    atomic_init(&tracer->refusals.count, 0ull);
    atomic_flag_clear(&tracer->refusals.claimed);
    atomic_init(&tracer->refusals.recorded, 0);
    dr_status status = create_tracer(tracer, desc, err);
    if (status != DR_OK) {
        dr_tracer_destroy(tracer);
        return status;
    }
    *out = tracer;
    return DR_OK;
}

void dr_tracer_destroy(dr_tracer *tracer)
{
    if (tracer == NULL)
        return;
    if (tracer->droplet_scene != NULL)
        rtcReleaseScene(tracer->droplet_scene);
    if (tracer->mesh_scene != NULL)
        rtcReleaseScene(tracer->mesh_scene);
    if (tracer->device != NULL)
        rtcReleaseDevice(tracer->device);
    dr_trace_free_droplets(&tracer->droplets);
    dr_trace_free_meshes(&tracer->meshes);
    free(tracer);
}

void dr_tracer_get_stats(const dr_tracer *tracer, dr_tracer_stats *stats)
{
    /* The counters are atomics inside a const object: read them through a
     * non-const view, as atomic_load of a const object is not portable C11. */
    dr_embree_log *log = (dr_embree_log *)(uintptr_t)&tracer->log;
    stats->build_seconds = tracer->build_seconds;
    stats->embree_bytes = atomic_load(&log->bytes);
    stats->embree_peak_bytes = atomic_load(&log->peak_bytes);
    stats->droplet_count = tracer->droplets.count;
    stats->mesh_count = tracer->meshes.count;
    stats->triangle_count = tracer->meshes.triangle_count;
    dr_refusal_log *refusals = (dr_refusal_log *)(uintptr_t)&tracer->refusals;
    stats->refused_queries = atomic_load(&refusals->count);
}
