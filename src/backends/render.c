/* render.c — dr_render and dr_render_desc_resolve: the backend of the
 * registry, one render plan for every backend, then the backend's render,
 * and what every result gets afterwards (the finite check, the common
 * statistics). */
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "backend.h"
#include "base_clock.h"
#include "dropref/dr_optics.h"
#include "render_plan.h"
#include "render_result.h"

static dr_status plan_for(const dr_render_desc *desc, render_plan *plan, dr_error *err)
{
    if (!desc)
        return dr_error_set(err, DR_ERR_INVALID, "render: no desc given");
    const dr_backend_info *info;
    dr_status st = dr_backend_find(desc->backend, &info, err);
    if (st != DR_OK)
        return st;
    return render_plan_make(desc, backend_registry_ops(info), plan, err);
}

/* FNV-1a, 64 bits. */
static uint64_t fnv1a(const char *text)
{
    uint64_t h = 0xcbf29ce484222325ull;
    for (const unsigned char *p = (const unsigned char *)text; *p; p++) {
        h ^= *p;
        h *= 0x100000001b3ull;
    }
    return h;
}

static void describe(const render_plan *p, dr_render_resolved *r)
{
    const dr_scene_data *s = p->scene;
    memset(r, 0, sizeof *r);
    r->backend = &p->backend->info;
    r->spp = p->sampler.spp;
    r->seed = p->sampler.seed;
    r->silhouette = p->silhouette.mode == DR_SILHOUETTE_EXACT ? DR_RENDER_SILHOUETTE_EXACT
                                                                : DR_RENDER_SILHOUETTE_HEMISPHERE;
    r->hemisphere_pole_axis = p->silhouette.pole == DR_POLE_AXIS;
    r->layers = (uint32_t)p->layers;
    r->threads = p->threads;
    r->entry_iterations = p->entry_iterations;
    r->tracer_memory = p->tracer_memory;
    backend_values_format(&p->backend->info, &p->options, r->options, sizeof r->options);
    char entry[32];
    if (p->entry_iterations == DR_ENTRY_EXACT)
        snprintf(entry, sizeof entry, "exact");
    else
        snprintf(entry, sizeof entry, "newton %d", p->entry_iterations);
    snprintf(r->description, sizeof r->description,
             "scene_hash=%s;frame=%s%lld;width=%u;height=%u;backend=%s;options=%s;spp=%u;"
             "seed=%" PRIu64 ";silhouette=%s;pole=%s;layers=%d;entry_solve=%s",
             s->hash_hex, s->has_frame ? "" : "none:", (long long)s->frame,
             (unsigned)s->camera.width, (unsigned)s->camera.height, r->backend->name, r->options,
             r->spp, r->seed, r->silhouette == DR_RENDER_SILHOUETTE_EXACT ? "exact" : "hemisphere",
             r->hemisphere_pole_axis ? "axis" : "eye", p->layers, entry);
    r->hash = fnv1a(r->description);
}

dr_status dr_render_desc_resolve(const dr_render_desc *desc, dr_render_resolved *out,
                                 dr_error *err)
{
    render_plan plan;
    dr_status st = plan_for(desc, &plan, err);
    if (st == DR_OK)
        describe(&plan, out);
    return st;
}

/* The entries every render has (docs/stats.md "render"). */
static dr_status common_stats(const render_plan *plan, const dr_image *r,
                              double seconds, dr_stats *stats, dr_error *err)
{
    dr_render_resolved res;
    describe(plan, &res);
    char hash[32];
    snprintf(hash, sizeof hash, "%016" PRIx64, res.hash);
    const char *spp = dr_image_attribute(r, "dropref:spp");
    dr_status st = dr_stats_set_text(stats, "render.backend", res.backend->name, err);
    if (st == DR_OK)
        st = dr_stats_set_text(stats, "render.options", res.options, err);
    if (st == DR_OK)
        st = dr_stats_set_text(stats, "render.plan_hash", hash, err);
    if (st == DR_OK)
        st = dr_stats_set_number(stats, "render.width", dr_image_width(r), err);
    if (st == DR_OK)
        st = dr_stats_set_number(stats, "render.height", dr_image_height(r), err);
    /* The samples taken: the metadata's, which a target-noise render
     * updates to the count it reached. */
    if (st == DR_OK)
        st = dr_stats_set_number(stats, "render.spp", spp ? strtod(spp, NULL) : res.spp, err);
    if (st == DR_OK)
        st = dr_stats_set_number(stats, "render.threads", res.threads, err);
    if (st == DR_OK)
        st = dr_stats_set_number(stats, "render.layers", res.layers, err);
    if (st == DR_OK)
        st = dr_stats_set_number(stats, "render.droplets", (double)plan->scene->droplet_count, err);
    if (st == DR_OK)
        st = dr_stats_set_number(stats, "render.image_bytes", (double)render_result_bytes(r), err);
    if (st == DR_OK)
        st = dr_stats_set_number(stats, "render.seconds", seconds, err);
    return st;
}

dr_status dr_render(const dr_render_desc *desc, dr_image **out, dr_error *err)
{
    *out = NULL;
    render_plan plan;
    dr_status st = plan_for(desc, &plan, err);
    if (st != DR_OK)
        return st;
    double start = base_clock_seconds();
    dr_image *r = NULL;
    if ((st = plan.backend->render(&plan, &r, desc->stats, err)) != DR_OK)
        return st;
    double seconds = base_clock_seconds() - start;
    st = render_result_check_finite(r, plan.scene->name, err);
    if (st == DR_OK && desc->stats)
        st = common_stats(&plan, r, seconds, desc->stats, err);
    if (st != DR_OK) {
        dr_image_destroy(r);
        return st;
    }
    *out = r;
    return DR_OK;
}
