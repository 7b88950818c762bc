/* flat_backend.c — a test-only CPU backend on the shell: a droplet is one
 * flat colour, the rest the environment. It exists to show what a new
 * backend needs (this file, a line in test_registry.def, a meson line) and
 * to run the conformance body over a backend written by nobody else. */
#include <string.h>

#include "backend.h"
#include "cpu_shell.h"
#include "render_result.h"

enum { OPT_BRIGHTNESS, OPT_COUNT };

static const dr_backend_option options[OPT_COUNT] = {
    [OPT_BRIGHTNESS] = {"brightness", DR_OPTION_REAL, NULL, 0.0, 10.0, "1",
                        "the droplets' colour scale"},
};

static const char *const layers[2] = {"droplet", "scenery"};

typedef struct flat_ctx {
    const render_plan *plan;
    const dr_tracer *tracer;
    const render_env *env;
    double brightness;
} flat_ctx;

static dr_status flat_init(void *ctx, const cpu_setup *setup, cpu_rounds *rounds, dr_error *err)
{
    (void)rounds;
    (void)err;
    flat_ctx *c = ctx;
    c->plan = setup->plan;
    c->tracer = setup->tracer;
    c->env = setup->env;
    c->brightness = setup->plan->options.v[OPT_BRIGHTNESS];
    return DR_OK;
}

static void flat_sample(const void *ctx, const cpu_sample_point *pt, cpu_sample *out,
                        cpu_view_hits *centre, uint64_t *counters)
{
    (void)centre;
    const flat_ctx *c = ctx;
    dr_ray ray = render_primary_ray(c->plan, pt->px, pt->py);
    cpu_view_hits hits;
    cpu_trace_view(c->tracer, c->plan, &ray, 1, &hits);
    counters[0]++;
    memset(out->layer, 0, 2 * sizeof out->layer[0]);
    out->covered = hits.count > 0;
    if (out->covered) {
        double b = c->brightness;
        out->layer[0] = (dr_rgb){0.2 * b, 0.5 * b, 0.8 * b};
    } else {
        out->layer[1] = dr_environment_lookup(c->env, ray.dir);
    }
}

static const cpu_backend flat_cpu = {
    .context_size = sizeof(flat_ctx),
    .env_use = CPU_ENV_LOOKUP,
    .counter_count = 1,
    .counter_names = {"render.rays"},
    .init = flat_init,
    .sample = flat_sample,
};

static dr_status flat_render(const render_plan *plan, dr_image **out, dr_stats *stats,
                             dr_error *err)
{
    return cpu_shell_render(plan, &flat_cpu, out, stats, err);
}

const backend_ops flat_backend = {
    .info = {
        .name = "flat",
        .summary = "test only: droplets as one flat colour over the environment",
        .caps = DR_BACKEND_CAP_ROWS | DR_BACKEND_CAP_EXACT_OUTLINE |
                DR_BACKEND_CAP_HEMISPHERE_OUTLINE,
        .layers = layers,
        .layer_count = 2,
        .options = options,
        .option_count = OPT_COUNT,
    },
    .render = flat_render,
};
