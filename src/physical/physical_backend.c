/* physical_backend.c — the physical backend (docs/model.md §13): its
 * options, its context, and one camera sample (path_trace.c) on the CPU
 * shell, in one pass or in rounds toward a noise target. Every sample is a
 * pure function of (pixel, sample index, seed), so any number of threads
 * gives the same bits. */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "backend.h"
#include "cpu_shell.h"
#include "physical_internal.h"

/* The rows of the option table below, in order. */
enum {
    OPT_TARGET_NOISE,
    OPT_MAX_SPP,
    OPT_POLARIZATION,
    OPT_NO_CONNECTIONS,
    OPT_NO_CAMERA_CONNECTIONS,
    OPT_CONNECTION_ORDERS,
    OPT_MAX_DEPTH,
    OPT_ROULETTE_DEPTH,
    OPT_COUNT
};

#define STR(x) #x
#define XSTR(x) STR(x)

static const dr_backend_option options[OPT_COUNT] = {
    [OPT_TARGET_NOISE] = {"target_noise", DR_OPTION_REAL, NULL, 0.0, DBL_MAX, "0",
                          "> 0: sample in rounds until the image's relative noise is\n"
                          "at most this (the first round takes the spp); 0: one pass"},
    [OPT_MAX_SPP] = {"max_spp", DR_OPTION_INT, NULL, 1, 1 << 24, "65536",
                     "the cap of target_noise's rounds"},
    [OPT_POLARIZATION] = {"polarization", DR_OPTION_CHOICE, "unpolarized|sp", 0, 0, "unpolarized",
                          "unpolarized: average s and p at every interface; sp: carry\n"
                          "them separately through each droplet"},
    [OPT_NO_CONNECTIONS] = {"no_connections", DR_OPTION_FLAG, NULL, 0, 1, "0",
                            "plain path tracing, no exact sun connections (neither onto\n"
                            "opaque points nor into the camera)"},
    [OPT_NO_CAMERA_CONNECTIONS] = {"no_camera_connections", DR_OPTION_FLAG, NULL, 0, 1, "0",
                                   "no camera connections: the sun seen in or through one\n"
                                   "droplet is left to pixel sampling (found by chance)"},
    [OPT_CONNECTION_ORDERS] = {"connection_orders", DR_OPTION_INT, NULL, 1,
                               DR_PHYSICAL_MAX_ORDERS, "2",
                               "connections (onto opaque points and into the camera)\n"
                               "solve internal reflections 0 .. K-1"},
    [OPT_MAX_DEPTH] = {"max_depth", DR_OPTION_INT, NULL, 1, 1 << 16, "256",
                       "path vertices at most"},
    [OPT_ROULETTE_DEPTH] = {"roulette_depth", DR_OPTION_INT, NULL, 1, 1 << 16, "4",
                            "Russian roulette from this vertex on"},
};

static const char *const class_layers[DR_PATH_CLASS_COUNT] = {
#define CLASS_NAME(NAME, layer) #layer,
    DR_PATH_CLASS_TABLE(CLASS_NAME)
#undef CLASS_NAME
};

const char *dr_path_class_name(int path_class)
{
    return path_class >= 0 && path_class < DR_PATH_CLASS_COUNT ? class_layers[path_class] : NULL;
}

static dr_status physical_resolve(const dr_scene_data *s, backend_values *v,
                                  backend_outlines *outlines, dr_error *err)
{
    (void)outlines; /* exact spheres, as info.caps says */
    if (v->v[OPT_TARGET_NOISE] == 0.0 && v->v[OPT_MAX_SPP] != 65536.0)
        return dr_error_set(err, DR_ERR_INVALID,
                            "%s: backend physical: max_spp applies with target_noise only",
                            s->name);
    return DR_OK;
}

static dr_status physical_init(void *ctx, const cpu_setup *setup, cpu_rounds *rounds,
                               dr_error *err)
{
    (void)err;
    phys_ctx *c = ctx;
    const render_plan *plan = setup->plan;
    const dr_scene_data *s = plan->scene;
    const backend_values *v = &plan->options;
    c->plan = plan;
    c->scene = s;
    c->tracer = setup->tracer;
    c->env = setup->env;
    c->env_sampler = setup->env_sampler;
    c->n = s->liquid.n;
    c->max_radius = s->droplet_radius_max;
    c->chi = s->liquid.absorption;
    c->polarized = (int)v->v[OPT_POLARIZATION] == DR_POLARIZATION_SP;
    c->connections = v->v[OPT_NO_CONNECTIONS] == 0.0;
    c->camera = c->connections && v->v[OPT_NO_CAMERA_CONNECTIONS] == 0.0;
    c->orders = (int)v->v[OPT_CONNECTION_ORDERS];
    c->max_depth = (int)v->v[OPT_MAX_DEPTH];
    c->roulette_depth = (int)v->v[OPT_ROULETTE_DEPTH];
    for (int k = 0; k < c->orders; k++)
        dr_exit_angle_range(c->n, k, &c->exit_lo[k], &c->exit_hi[k]);
    phys_sun_init(&c->sun, &s->light);
    phys_camera_init(c);
    rounds->target_noise = v->v[OPT_TARGET_NOISE];
    rounds->max_spp = (uint32_t)v->v[OPT_MAX_SPP];
    return DR_OK;
}

static void physical_sample(const void *ctx, const cpu_sample_point *pt, cpu_sample *out,
                            cpu_view_hits *centre, uint64_t *counters)
{
    (void)centre; /* the shell traces the pixel centre */
    const phys_ctx *c = ctx;
    phys_rng rng = phys_rng_make(c->plan->sampler.seed, pt->pixel, pt->index);
    phys_sample smp;
    phys_trace_sample(c, pt->px, pt->py, &rng, counters, &smp);
    memcpy(out->layer, smp.cls, sizeof smp.cls);
    out->covered = smp.covered;
}

static dr_status physical_finish(const void *ctx, const cpu_outcome *o, dr_image *r,
                                 dr_stats *stats, dr_error *err)
{
    const phys_ctx *c = ctx;
    double target = c->plan->options.v[OPT_TARGET_NOISE];
    char buf[128];
    dr_status st = dr_image_set_attribute(r, "dropref:polarization",
                                          c->polarized ? "sp" : "unpolarized", err);
    if (c->connections)
        snprintf(buf, sizeof buf, "exact, orders 0..%d", c->orders - 1);
    else
        snprintf(buf, sizeof buf, "off");
    if (st == DR_OK)
        st = dr_image_set_attribute(r, "dropref:sun_connections", buf, err);
    if (c->camera)
        snprintf(buf, sizeof buf, "exact, orders -1..%d", c->orders - 1);
    else
        snprintf(buf, sizeof buf, "off");
    if (st == DR_OK)
        st = dr_image_set_attribute(r, "dropref:camera_connections", buf, err);
    snprintf(buf, sizeof buf, "%.17g", c->scene->light.angular_radius_degrees);
    if (st == DR_OK)
        st = dr_image_set_attribute(r, "dropref:light_angular_radius_degrees", buf, err);
    snprintf(buf, sizeof buf, "%.6g", o->relative_noise);
    if (st == DR_OK)
        st = dr_image_set_attribute(r, "dropref:relative_noise", buf, err);
    if (st == DR_OK && target > 0.0) {
        snprintf(buf, sizeof buf, "%.6g", target);
        st = dr_image_set_attribute(r, "dropref:target_noise", buf, err);
    }
    size_t pixels = (size_t)c->scene->camera.width * c->scene->camera.height;
    if (st == DR_OK && stats)
        st = dr_stats_set_number(stats, "physical.paths", (double)pixels * o->spp, err);
    return st;
}

static const cpu_backend physical_cpu = {
    .context_size = sizeof(phys_ctx),
    .env_use = CPU_ENV_LIGHT,
    .counter_count = PHYS_COUNTERS,
    .counter_names = {"render.rays", "physical.connections", "physical.connection_paths",
                      "physical.camera_connections", "physical.camera_paths"},
    .init = physical_init,
    .sample = physical_sample,
    .splat_items = phys_camera_items,
    .splat_rows = phys_camera_rows,
    .splat_sample = phys_camera_sample,
    .finish = physical_finish,
};

static dr_status physical_render(const render_plan *plan, dr_image **out, dr_stats *stats,
                                 dr_error *err)
{
    return cpu_shell_render(plan, &physical_cpu, out, stats, err);
}

const backend_ops physical_backend = {
    .info = {
        .name = "physical",
        .summary = "what physics says: exact dielectric spheres, path traced with exact sun "
                   "connections (docs/model.md §13)",
        .caps = DR_BACKEND_CAP_ROWS | DR_BACKEND_CAP_EXACT_OUTLINE,
        .layers = class_layers,
        .layer_count = DR_PATH_CLASS_COUNT,
        .options = options,
        .option_count = OPT_COUNT,
    },
    .resolve = physical_resolve,
    .render = physical_render,
};
