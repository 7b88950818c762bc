/* physical_render.c — the physical backend (docs/model.md §13): the
 * samples of every pixel on the render plan's rows and threads, in one pass
 * (spp given) or in rounds until the image's relative noise reaches the
 * target; the result's channels; the statistics. Every sample is a pure
 * function of (pixel, sample index, seed) and each pixel's sums run over
 * its samples in index order, so any number of threads gives the same
 * bits. */
#include <math.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base_clock.h"
#include "physical_internal.h"
#include "render_result.h"
#include "render_rgb.h"
#include "render_rows.h"
#include "render_tracer.h"

enum { DEFAULT_MAX_SPP = 65536, DEFAULT_MAX_DEPTH = 256, DEFAULT_ROULETTE = 4,
       DEFAULT_ORDERS = 2, FIRST_ROUND_MIN = 8 };

/* One pixel's sums over the samples taken so far. */
typedef struct pixel_acc {
    dr_rgb sum, sq;
    dr_rgb cls[DR_PATH_CLASS_COUNT];
    uint32_t covered;
} pixel_acc;

typedef struct phys_job {
    const phys_ctx *ctx;
    result_planes planes;
    float *cls_planes[DR_PATH_CLASS_COUNT][3];
    pixel_acc *acc;          /* rounds: every pixel's sums; NULL in one pass */
    uint32_t k0, k1;         /* this round's sample indices */
    render_sampler sampler;  /* this round's sample positions */
    int first_round;
    atomic_ullong segments, connections, connection_paths;
} phys_job;

/* depth.Z, normal.*, id.id, layers.count from the pixel-centre ray, as the
 * model stores them (docs/model.md §11), with the exact silhouette. */
static void store_aux(const phys_ctx *c, const result_planes *pl, size_t p, uint32_t i, uint32_t j)
{
    dr_ray ray = render_primary_ray(c->plan, i + 0.5, j + 0.5);
    dr_opaque_hit oh;
    int opaque = dr_tracer_intersect_opaque(c->tracer, &ray, &oh);
    dr_ray peel = ray;
    if (opaque)
        peel.tmax = oh.t;
    dr_droplet_hit hits[DR_MAX_LAYERS];
    int layers = c->plan->layers < DR_MAX_LAYERS ? c->plan->layers : DR_MAX_LAYERS;
    int count = dr_tracer_droplet_layers(c->tracer, &peel, &c->plan->silhouette, layers, hits);
    double t = INFINITY;
    dr_vec3 n = {0.0, 0.0, 0.0};
    if (count > 0) {
        t = hits[0].t;
        n = hits[0].normal;
    } else if (opaque) {
        t = oh.t;
        n = oh.normal;
        if (n.x * ray.dir.x + n.y * ray.dir.y + n.z * ray.dir.z > 0.0) {
            n.x = -n.x;
            n.y = -n.y;
            n.z = -n.z;
        }
    }
    pl->depth[p] = (float)render_view_depth(c->plan, &ray, t);
    pl->normal[0][p] = (float)n.x;
    pl->normal[1][p] = (float)n.y;
    pl->normal[2][p] = (float)n.z;
    pl->id[p] = count > 0 ? (float)hits[0].droplet : -1.0f;
    pl->layer_count[p] = (float)count;
}

static void finish_pixel(const phys_job *job, size_t p, const pixel_acc *a, uint32_t spp)
{
    result_finish_beauty(&job->planes, p, spp, a->sum, a->sq, a->covered);
    double inv = 1.0 / spp;
    for (int k = 0; k < DR_PATH_CLASS_COUNT; k++) {
        job->cls_planes[k][0][p] = (float)(a->cls[k].r * inv);
        job->cls_planes[k][1][p] = (float)(a->cls[k].g * inv);
        job->cls_planes[k][2][p] = (float)(a->cls[k].b * inv);
    }
}

static void render_row(void *user, uint32_t j)
{
    phys_job *job = user;
    const phys_ctx *c = job->ctx;
    uint32_t width = c->scene->camera.width;
    phys_counters counters = {0, 0, 0};
    for (uint32_t i = 0; i < width; i++) {
        size_t p = (size_t)j * width + i;
        pixel_acc local;
        pixel_acc *a = job->acc ? &job->acc[p] : &local;
        if (!job->acc)
            memset(&local, 0, sizeof local);
        for (uint32_t k = job->k0; k < job->k1; k++) {
            double ox, oy;
            render_sampler_offset(&job->sampler, p, k - job->k0, &ox, &oy);
            phys_rng rng = phys_rng_make(c->plan->sampler.seed, p, k);
            phys_sample smp;
            phys_trace_sample(c, i + ox, j + oy, &rng, &counters, &smp);
            dr_rgb b = rgb_all(0.0);
            for (int q = 0; q < DR_PATH_CLASS_COUNT; q++) {
                a->cls[q] = rgb_add(a->cls[q], smp.cls[q]);
                b = rgb_add(b, smp.cls[q]);
            }
            a->sum = rgb_add(a->sum, b);
            a->sq = rgb_add(a->sq, rgb_mul(b, b));
            a->covered += (uint32_t)smp.covered;
        }
        if (!job->acc)
            finish_pixel(job, p, a, job->k1);
        if (job->first_round)
            store_aux(c, &job->planes, p, i, j);
    }
    atomic_fetch_add(&job->segments, counters.segments);
    atomic_fetch_add(&job->connections, counters.connections);
    atomic_fetch_add(&job->connection_paths, counters.connection_paths);
}

/* **Relative noise** (docs/model.md §13): the root-mean-square standard
 * error of the pixel means over the image (all pixels, R, G, B) divided by
 * the mean of the pixel means. */
static double relative_noise(const pixel_acc *acc, size_t pixels, uint32_t spp)
{
    double var = 0.0, mean = 0.0;
    for (size_t p = 0; p < pixels; p++) {
        const double s[3] = {acc[p].sum.r, acc[p].sum.g, acc[p].sum.b};
        const double q[3] = {acc[p].sq.r, acc[p].sq.g, acc[p].sq.b};
        for (int ch = 0; ch < 3; ch++) {
            double m = s[ch] / spp;
            double v = spp > 1 ? (q[ch] - spp * m * m) / (spp - 1.0) : 0.0;
            var += v > 0.0 ? v / spp : 0.0;
            mean += m;
        }
    }
    if (!(mean > 0.0))
        return var > 0.0 ? HUGE_VAL : 0.0;
    return sqrt(var / (3.0 * pixels)) / (mean / (3.0 * pixels));
}

typedef struct progress_map {
    void (*progress)(void *user, double fraction);
    void *user;
    double done, span, last; /* this round maps [0, 1] to [done, done + span] */
} progress_map;

static void mapped_progress(void *user, double fraction)
{
    progress_map *m = user;
    double f = m->done + m->span * fraction;
    if (f > 1.0)
        f = 1.0;
    if (f < m->last)
        f = m->last;
    m->last = f;
    m->progress(m->user, f);
}

static dr_status make_ctx(const render_plan *plan, const dr_physical_options *o, phys_ctx *c,
                          dr_error *err)
{
    const dr_scene_data *s = plan->scene;
    memset(c, 0, sizeof *c);
    c->plan = plan;
    c->scene = s;
    c->n = s->liquid.n;
    c->max_radius = s->droplet_radius_max;
    c->chi = s->liquid.absorption;
    c->polarized = o->polarization == DR_POLARIZATION_SP;
    c->connections = !o->no_connections;
    c->orders = o->connection_orders ? o->connection_orders : DEFAULT_ORDERS;
    c->max_depth = o->max_depth ? o->max_depth : DEFAULT_MAX_DEPTH;
    c->roulette_depth = o->roulette_depth ? o->roulette_depth : DEFAULT_ROULETTE;
    if ((unsigned)o->polarization > DR_POLARIZATION_SP)
        return dr_error_set(err, DR_ERR_INVALID, "%s: physical.polarization: unknown value %d",
                            s->name, (int)o->polarization);
    if (c->orders < 1 || c->orders > DR_PHYSICAL_MAX_ORDERS)
        return dr_error_set(err, DR_ERR_INVALID,
                            "%s: physical.connection_orders must be in [1, %d] (got %d)", s->name,
                            DR_PHYSICAL_MAX_ORDERS, c->orders);
    if (c->max_depth < 1 || c->roulette_depth < 1)
        return dr_error_set(err, DR_ERR_INVALID,
                            "%s: physical.max_depth and roulette_depth must be >= 1 (got %d, %d)",
                            s->name, c->max_depth, c->roulette_depth);
    if (!(o->target_noise >= 0.0) || !isfinite(o->target_noise))
        return dr_error_set(err, DR_ERR_INVALID,
                            "%s: physical.target_noise must be a finite number >= 0 (got %g)",
                            s->name, o->target_noise);
    /* Rounds ask the rows again and measure the noise of the whole image:
     * a tile source hands each tile out once, and a process renders only
     * some tiles, so neither holds. */
    if (o->target_noise > 0.0 && plan->tiles)
        return dr_error_set(err, DR_ERR_UNSUPPORTED,
                            "%s: physical.target_noise needs the whole image in one process; "
                            "rendering by tiles (over MPI ranks) takes a fixed spp",
                            s->name);
    for (int k = 0; k < c->orders; k++)
        dr_exit_angle_range(c->n, k, &c->exit_lo[k], &c->exit_hi[k]);
    phys_sun_init(&c->sun, &s->light);
    dr_environment env = s->environment;
    /* The light is the sun: the sky's own disc (docs/model.md §10) would
     * count it twice. */
    env.sky.has_sun = 0;
    dr_status st = render_env_init(&c->env, &env, render_memory_left(s), err);
    if (st != DR_OK) {
        dr_error_prefix(err, "%s", s->name);
        return st;
    }
    if ((st = render_env_sampler_init(&c->env_sampler, &c->env, err)) != DR_OK) {
        render_env_release(&c->env);
        return st;
    }
    return DR_OK;
}

static dr_status add_attrs(dr_render_result *r, const phys_ctx *c, const dr_physical_options *o,
                           uint32_t spp, double noise, dr_error *err)
{
    char buf[128];
    dr_status st;
    snprintf(buf, sizeof buf, "%u", spp);
    if ((st = render_result_set_attr(r, "dropref:spp", buf, err)) != DR_OK)
        return st;
    if ((st = render_result_add_attr(r, "dropref:polarization",
                                     c->polarized ? "sp" : "unpolarized", err)) != DR_OK)
        return st;
    if (c->connections)
        snprintf(buf, sizeof buf, "exact, orders 0..%d", c->orders - 1);
    else
        snprintf(buf, sizeof buf, "off");
    if ((st = render_result_add_attr(r, "dropref:sun_connections", buf, err)) != DR_OK)
        return st;
    snprintf(buf, sizeof buf, "%.17g", c->scene->light.angular_radius_degrees);
    if ((st = render_result_add_attr(r, "dropref:light_angular_radius_degrees", buf, err)) != DR_OK)
        return st;
    snprintf(buf, sizeof buf, "%.6g", noise);
    if ((st = render_result_add_attr(r, "dropref:relative_noise", buf, err)) != DR_OK)
        return st;
    if (o->target_noise > 0.0) {
        snprintf(buf, sizeof buf, "%.6g", o->target_noise);
        st = render_result_add_attr(r, "dropref:target_noise", buf, err);
    }
    return st;
}

dr_status physical_backend_render(const render_plan *plan_in, const dr_physical_options *options,
                                  dr_render_result **out, dr_error *err)
{
    *out = NULL;
    static const dr_physical_options defaults = {0};
    const dr_physical_options *o = options ? options : &defaults;
    render_plan plan = *plan_in;
    const dr_scene_data *s = plan.scene;
    int rounds_mode = o->target_noise > 0.0;
    uint32_t max_spp = o->max_spp ? o->max_spp : DEFAULT_MAX_SPP;
    uint32_t first = plan.sampler.spp;
    if (rounds_mode && first < FIRST_ROUND_MIN)
        first = FIRST_ROUND_MIN;
    if (rounds_mode && first > max_spp)
        first = max_spp;
    render_sampler_init(&plan.sampler, first, plan.sampler.seed);

    phys_ctx ctx;
    dr_status st = make_ctx(&plan, o, &ctx, err);
    if (st != DR_OK)
        return st;
    dr_render_result *r = NULL;
    phys_job job;
    memset(&job, 0, sizeof job);
    job.ctx = &ctx;
    atomic_init(&job.segments, 0);
    atomic_init(&job.connections, 0);
    atomic_init(&job.connection_paths, 0);
    dr_tracer *tracer = NULL;
    static const char *const rgb_names[3] = {"R", "G", "B"};
    /* Held to the scene's memory budget with the result: the path-class
     * layers and, with a target noise, the per-pixel sums of the rounds. */
    size_t host_planes = 3 * (size_t)DR_PATH_CLASS_COUNT +
                         (rounds_mode ? (sizeof *job.acc + sizeof(float) - 1) / sizeof(float) : 0);
    st = render_result_create(&plan, host_planes, &r, &job.planes, err);
    for (int k = 0; st == DR_OK && k < DR_PATH_CLASS_COUNT; k++)
        st = render_result_add_layer(r, dr_path_class_name(k), 3, rgb_names, job.cls_planes[k], err);
    size_t pixels = (size_t)s->camera.width * s->camera.height;
    if (st == DR_OK && rounds_mode && !(job.acc = calloc(pixels, sizeof *job.acc)))
        st = dr_error_set(err, DR_ERR_NOMEM, "%s: no memory for the sums of %zu pixels", s->name,
                          pixels);
    if (st == DR_OK)
        st = render_tracer_build(&plan, &tracer, err);
    ctx.tracer = tracer;

    progress_map pm = {plan.progress, plan.progress_user, 0.0, 1.0, 0.0};
    if (plan.progress) {
        plan.progress = mapped_progress;
        plan.progress_user = &pm;
    }
    double start = base_clock_seconds();
    uint32_t done = 0;
    int rounds = 0;
    double noise = 0.0;
    while (st == DR_OK) {
        uint32_t count = first;
        if (done > 0) {
            /* Noise ∝ 1/√spp: the samples the target needs, at most
             * doubling per round, within the cap. */
            double need = done * (noise / o->target_noise) * (noise / o->target_noise);
            double more = ceil(need * 1.05) - done;
            if (more < FIRST_ROUND_MIN)
                more = FIRST_ROUND_MIN;
            if (more > done)
                more = done;
            if (more > (double)(max_spp - done))
                more = (double)(max_spp - done);
            count = (uint32_t)more;
        }
        job.k0 = done;
        job.k1 = done + count;
        job.first_round = done == 0;
        if (rounds_mode)
            render_sampler_init(&job.sampler, count,
                                plan.sampler.seed ^ (0x9E3779B97F4A7C15ull * (done + 1u)));
        else
            job.sampler = plan.sampler;
        if (rounds_mode) {
            double predicted = done > 0 && noise > 0.0 ? done * (noise / o->target_noise) *
                                                             (noise / o->target_noise)
                                                       : 4.0 * count;
            if (predicted < job.k1)
                predicted = job.k1;
            pm.done = pm.last;
            pm.span = (double)count / predicted * (1.0 - pm.done) /
                      fmax(1e-9, 1.0 - (double)done / predicted);
            if (pm.done + pm.span > 1.0)
                pm.span = 1.0 - pm.done;
        }
        st = render_rows_run(&plan, s->camera.height, render_row, &job, err);
        if (st == DR_OK)
            st = render_tracer_check(&plan, tracer, "physical", err);
        if (st != DR_OK)
            break;
        done = job.k1;
        rounds++;
        if (!rounds_mode)
            break;
        noise = relative_noise(job.acc, pixels, done);
        if (noise <= o->target_noise || done >= max_spp)
            break;
    }
    double seconds = base_clock_seconds() - start;
    if (st == DR_OK && rounds_mode)
        for (size_t p = 0; p < pixels; p++)
            finish_pixel(&job, p, &job.acc[p], done);
    /* One pass: the same measure, from the stored planes (float); with a
     * tile source only this process's rows are there, and the layer that
     * puts the image together measures it again (src/mpi/). */
    if (st == DR_OK && !rounds_mode)
        noise = render_result_relative_noise(r);
    if (st == DR_OK)
        st = add_attrs(r, &ctx, o, done, noise, err);
    if (st == DR_OK && plan_in->progress)
        plan_in->progress(plan_in->progress_user, 1.0);

    if (st == DR_OK) {
        dr_tracer_stats ts;
        dr_tracer_get_stats(tracer, &ts);
        dr_render_stats stats = {0};
        stats.seconds = seconds;
        stats.build_seconds = ts.build_seconds;
        stats.rays = atomic_load(&job.segments);
        stats.droplets = ts.droplet_count;
        stats.triangles = ts.triangle_count;
        stats.embree_peak_bytes = ts.embree_peak_bytes;
        stats.threads = plan.threads;
        stats.spp = done;
        render_result_set_stats(r, &stats);
        if (o->stats) {
            dr_physical_stats *ps = o->stats;
            ps->spp = done;
            ps->rounds = rounds;
            ps->relative_noise = noise;
            ps->paths = (uint64_t)pixels * done;
            ps->segments = stats.rays;
            ps->connections = atomic_load(&job.connections);
            ps->connection_paths = atomic_load(&job.connection_paths);
            ps->seconds = seconds;
        }
    }
    free(job.acc);
    dr_tracer_destroy(tracer);
    render_env_sampler_release(&ctx.env_sampler);
    render_env_release(&ctx.env);
    if (st != DR_OK) {
        dr_render_result_destroy(r);
        return st;
    }
    *out = r;
    return DR_OK;
}
