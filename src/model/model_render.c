/* model_render.c — the model backend: the pixel of docs/model.md §11 on the
 * render plan's rows and threads. Each pixel is a pure function of the
 * scene and its coordinates, so any number of threads produce the same
 * bits. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "base_clock.h"
#include "dropref/dr_optics.h"
#include "model_internal.h"
#include "opaque_shading.h"
#include "render_result.h"
#include "render_rgb.h"
#include "render_rows.h"
#include "render_tracer.h"

typedef struct model_job {
    const model_ctx *ctx;
    result_planes planes;
} model_job;

/* Depth, normal, id and layer count from what the pixel-centre ray meets
 * (§11). */
static void store_aux(const model_ctx *c, const dr_ray *ray, const ray_hits *h, size_t p,
                      const result_planes *pl)
{
    double t = INFINITY;
    dr_vec3 n = {0.0, 0.0, 0.0};
    if (h->count > 0) {
        t = h->hits[0].t;
        n = h->hits[0].normal;
    } else if (h->hit_opaque) {
        t = h->opaque.t;
        n = opaque_facing_normal(h->opaque.normal, ray->dir);
    }
    pl->depth[p] = (float)render_view_depth(c->plan, ray, t);
    pl->normal[0][p] = (float)n.x;
    pl->normal[1][p] = (float)n.y;
    pl->normal[2][p] = (float)n.z;
    pl->id[p] = h->count > 0 ? (float)h->hits[0].droplet : -1.0f;
    pl->layer_count[p] = (float)h->count;
}

static void render_pixel(const model_ctx *c, uint32_t i, uint32_t j, const result_planes *pl)
{
    const render_plan *plan = c->plan;
    uint32_t width = c->scene->camera.width;
    size_t p = (size_t)j * width + i;
    uint32_t spp = plan->sampler.spp;
    dr_rgb sum[DR_TERM_COUNT];
    memset(sum, 0, sizeof sum);
    dr_rgb beauty_sum = rgb_all(0.0), beauty_sq = rgb_all(0.0);
    uint32_t covered = 0;
    ray_hits hits;
    /* At 1 spp the sample is the pixel centre: one trace of all K layers
     * serves both the shading and the auxiliary layers. */
    int layers = spp == 1 ? plan->layers : plan->shaded_layers;
    for (uint32_t k = 0; k < spp; k++) {
        double ox, oy;
        render_sampler_offset(&plan->sampler, p, k, &ox, &oy);
        dr_ray ray = render_primary_ray(plan, i + ox, j + oy);
        trace_ray(c, &ray, layers, &hits);
        ray_radiance rr;
        composite_ray(c, &ray, &hits, &rr);
        dr_rgb b = rgb_all(0.0);
        for (int t = 0; t < DR_TERM_COUNT; t++) {
            sum[t] = rgb_add(sum[t], rr.term[t]);
            b = rgb_add(b, rr.term[t]);
        }
        beauty_sum = rgb_add(beauty_sum, b);
        beauty_sq = rgb_add(beauty_sq, rgb_mul(b, b));
        covered += (uint32_t)rr.covered;
        if (spp == 1)
            store_aux(c, &ray, &hits, p, pl);
    }
    result_finish_pixel(pl, p, spp, sum, beauty_sum, beauty_sq, covered);
    if (spp > 1) {
        dr_ray centre = render_primary_ray(plan, i + 0.5, j + 0.5);
        trace_ray(c, &centre, plan->layers, &hits);
        store_aux(c, &centre, &hits, p, pl);
    }
}

static void render_row(void *user, uint32_t j)
{
    const model_job *job = user;
    uint32_t width = job->ctx->scene->camera.width;
    for (uint32_t i = 0; i < width; i++)
        render_pixel(job->ctx, i, j, &job->planes);
}

dr_status model_backend_render(const render_plan *plan, dr_render_result **out, dr_error *err)
{
    *out = NULL;
    const dr_scene_data *s = plan->scene;
    model_ctx ctx;
    memset(&ctx, 0, sizeof ctx);
    ctx.plan = plan;
    ctx.scene = s;
    ctx.model.liquid = &s->liquid;
    ctx.model.light_dir = s->light.direction;
    ctx.model.light_rgb = s->light.intensity;
    ctx.model.effects = s->effects;
    ctx.model.entry_iterations = plan->entry_iterations;
    ctx.model.env = &ctx.env;

    dr_render_result *r = NULL;
    model_job job;
    job.ctx = &ctx;
    dr_status st = render_result_create(plan, 0, &r, &job.planes, err);
    if (st != DR_OK)
        return st;
    if ((st = render_env_init(&ctx.env, &s->environment, render_memory_left(s), err)) != DR_OK) {
        dr_error_prefix(err, "%s", s->name);
        dr_render_result_destroy(r);
        return st;
    }
    dr_tracer *tracer = NULL;
    if ((st = render_tracer_build(plan, &tracer, err)) != DR_OK) {
        render_env_release(&ctx.env);
        dr_render_result_destroy(r);
        return st;
    }
    ctx.tracer = tracer;

    double start = base_clock_seconds();
    st = render_rows_run(plan, s->camera.height, render_row, &job, err);
    if (st == DR_OK)
        st = render_tracer_check(plan, tracer, "model", err);
    double seconds = base_clock_seconds() - start;

    dr_tracer_stats ts;
    dr_tracer_get_stats(tracer, &ts);
    dr_render_stats stats = {0};
    stats.seconds = seconds;
    stats.build_seconds = ts.build_seconds;
    stats.rays = (uint64_t)s->camera.width * s->camera.height * (plan->sampler.spp + 1u);
    stats.droplets = ts.droplet_count;
    stats.triangles = ts.triangle_count;
    stats.embree_peak_bytes = ts.embree_peak_bytes;
    stats.threads = plan->threads;
    stats.spp = plan->sampler.spp;
    render_result_set_stats(r, &stats);
    dr_tracer_destroy(tracer);
    render_env_release(&ctx.env);
    if (st == DR_OK)
        st = render_result_check_finite(r, s->name, err);
    if (st != DR_OK) {
        dr_render_result_destroy(r);
        return st;
    }
    *out = r;
    return DR_OK;
}
