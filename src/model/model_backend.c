/* model_backend.c — the model backend: the pixel of docs/model.md §11, one
 * camera sample at a time, on the CPU shell (cpu_shell.h). Each sample is a
 * pure function of the scene and its image point, so any number of threads
 * produce the same bits. */
#include <string.h>

#include "backend.h"
#include "dropref/dr_optics.h"
#include "model_internal.h"

static dr_status model_init(void *ctx, const cpu_setup *setup, cpu_rounds *rounds, dr_error *err)
{
    (void)rounds; /* one pass of the plan's spp */
    (void)err;
    model_ctx *c = ctx;
    const dr_scene_data *s = setup->plan->scene;
    c->plan = setup->plan;
    c->scene = s;
    c->tracer = setup->tracer;
    c->env = setup->env;
    c->model.liquid = &s->liquid;
    c->model.light_dir = s->light.direction;
    c->model.light_rgb = s->light.intensity;
    c->model.effects = s->effects;
    c->model.entry_iterations = setup->plan->entry_iterations;
    c->model.env = setup->env;
    return DR_OK;
}

static void model_sample(const void *ctx, const cpu_sample_point *pt, cpu_sample *out,
                         cpu_view_hits *centre, uint64_t *counters)
{
    const model_ctx *c = ctx;
    const render_plan *plan = c->plan;
    cpu_view_hits local;
    cpu_view_hits *hits = centre ? centre : &local;
    /* The pixel-centre sample traces all K layers: one trace serves the
     * shading and the auxiliary layers. */
    int layers = centre ? plan->layers : plan->shaded_layers;
    dr_ray ray = render_primary_ray(plan, pt->px, pt->py);
    cpu_trace_view(c->tracer, plan, &ray, layers, hits);
    counters[0]++;
    ray_radiance rr;
    composite_ray(c, &ray, hits, &rr);
    memcpy(out->layer, rr.term, sizeof rr.term);
    out->covered = rr.covered;
}

static const cpu_backend model_cpu = {
    .context_size = sizeof(model_ctx),
    .env_use = CPU_ENV_LOOKUP,
    .counter_count = 1,
    .counter_names = {"render.rays"},
    .fills_centre_hits = 1,
    .init = model_init,
    .sample = model_sample,
};

static dr_status model_render(const render_plan *plan, dr_image **out, dr_stats *stats,
                              dr_error *err)
{
    return cpu_shell_render(plan, &model_cpu, out, stats, err);
}

const backend_ops model_backend = {
    .info = {
        .name = "model",
        .summary = "the method of docs/model.md in double precision: the reference",
        .caps = DR_BACKEND_CAP_ROWS | DR_BACKEND_CAP_EXACT_OUTLINE |
                DR_BACKEND_CAP_HEMISPHERE_OUTLINE | DR_BACKEND_CAP_ENTRY_SOLVE,
        .layers = render_term_layers,
        .layer_count = DR_TERM_COUNT,
    },
    .render = model_render,
};
