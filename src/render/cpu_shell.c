/* cpu_shell.c — the render of every CPU backend (cpu_shell.h): set-up, the
 * pixel loop over rows and threads (with the splat pass, cpu_splat.c, of
 * each row before its pixels are finished), the rounds toward a noise
 * target, the metadata and the statistics. */
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base_clock.h"
#include "cpu_shell_internal.h"
#include "image_budget.h"
#include "render_rgb.h"
#include "render_rows.h"
#include "render_tracer.h"

/* The first round toward a noise target takes at least this many samples:
 * fewer give too rough a noise estimate to plan the next round on. */
enum { FIRST_ROUND_MIN = 8 };

/* One pixel's sums over the samples taken so far. */
typedef struct pixel_sums {
    dr_rgb layer[RENDER_MAX_LAYERS];
    dr_rgb sum, sq;
    uint32_t covered;
} pixel_sums;

/* One pixel's splat sums over the rounds so far (cpu_splat_row's sum, var). */
typedef struct splat_sums {
    dr_rgb sum, var;
} splat_sums;

typedef struct shell_job {
    const render_plan *plan;
    const cpu_backend *b;
    const void *ctx;
    const dr_tracer *tracer;
    result_planes planes;
    int layers;              /* radiance layers */
    pixel_sums *acc;         /* rounds: every pixel's sums; NULL in one pass */
    uint32_t k0, k1;         /* this round's sample indices */
    render_sampler sampler;  /* this round's sample positions */
    int first_round;         /* the auxiliary layers are stored in it */
    int centre_from_sample;  /* one sample at the centre, whose hits the backend fills */
    atomic_ullong counters[CPU_MAX_COUNTERS];
    atomic_ullong aux_rays;
    /* The splat pass (cpu_shell.h), when the backend has items: */
    int splat;
    cpu_splat_index splat_ix;
    splat_sums *splat_acc;   /* rounds: every pixel's splat sums; NULL in one pass */
    atomic_int splat_failed; /* a row found no memory for its splats */
    atomic_ullong splat_ns;  /* the pass's time, summed over the threads */
} shell_job;

/* Stores pixel p; sp: its splat sums (NULL without a splat pass). */
static void finish_pixel(const shell_job *job, size_t p, const pixel_sums *a, uint32_t spp,
                         const splat_sums *sp)
{
    if (sp)
        result_finish_pixel_splat(&job->planes, p, spp, job->layers, a->layer, a->sum, a->sq,
                                  a->covered, sp->sum, sp->var);
    else
        result_finish_pixel(&job->planes, p, spp, job->layers, a->layer, a->sum, a->sq,
                            a->covered);
}

static void shell_row(void *user, uint32_t j)
{
    shell_job *job = user;
    const render_plan *plan = job->plan;
    uint32_t width = plan->scene->camera.width;
    uint64_t counters[CPU_MAX_COUNTERS] = {0};
    uint64_t aux_rays = 0;
    cpu_view_hits hits;
    cpu_splat_row sr;
    if (job->splat) {
        if (!cpu_splat_row_alloc(&sr, width, job->layers)) {
            atomic_store(&job->splat_failed, 1);
            return;
        }
        double t = cpu_splat_row_run(job->b, job->ctx, &job->splat_ix, j, job->k0, job->k1, &sr,
                                     counters);
        atomic_fetch_add(&job->splat_ns, (unsigned long long)(t * 1e9));
    }
    for (uint32_t i = 0; i < width; i++) {
        size_t p = (size_t)j * width + i;
        pixel_sums local;
        pixel_sums *a = job->acc ? &job->acc[p] : &local;
        if (!job->acc)
            memset(&local, 0, sizeof local);
        for (uint32_t k = job->k0; k < job->k1; k++) {
            double ox, oy;
            render_sampler_offset(&job->sampler, p, k - job->k0, &ox, &oy);
            cpu_sample_point pt = {i, j, p, k, i + ox, j + oy};
            cpu_sample s;
            job->b->sample(job->ctx, &pt, &s, job->centre_from_sample ? &hits : NULL, counters);
            dr_rgb b = rgb_all(0.0);
            for (int q = 0; q < job->layers; q++) {
                a->layer[q] = rgb_add(a->layer[q], s.layer[q]);
                b = rgb_add(b, s.layer[q]);
            }
            a->sum = rgb_add(a->sum, b);
            a->sq = rgb_add(a->sq, rgb_mul(b, b));
            a->covered += (uint32_t)s.covered;
        }
        splat_sums here = {{0, 0, 0}, {0, 0, 0}};
        if (job->splat) {
            /* After the pixel's own samples: one order for its sums. */
            for (int q = 0; q < job->layers; q++)
                a->layer[q] = rgb_add(a->layer[q], sr.layer[(size_t)i * job->layers + q]);
            here.sum = sr.sum[i];
            here.var = sr.var[i];
            if (job->splat_acc) {
                splat_sums *g = &job->splat_acc[p];
                g->sum = rgb_add(g->sum, here.sum);
                g->var = rgb_add(g->var, here.var);
            }
        }
        if (!job->acc)
            finish_pixel(job, p, a, job->k1, job->splat ? &here : NULL);
        if (!job->first_round)
            continue;
        dr_ray centre = render_primary_ray(plan, i + 0.5, j + 0.5);
        if (!job->centre_from_sample) {
            cpu_trace_view(job->tracer, plan, &centre, plan->layers, &hits);
            aux_rays++;
        }
        cpu_store_aux(plan, &centre, &hits, p, &job->planes);
    }
    if (job->splat)
        cpu_splat_row_free(&sr);
    for (int c = 0; c < job->b->counter_count; c++)
        atomic_fetch_add(&job->counters[c], counters[c]);
    atomic_fetch_add(&job->aux_rays, aux_rays);
}

/* **Relative noise** (docs/model.md §13) of the sums: the root-mean-square
 * standard error of the pixel means over the image (all pixels, R, G, B)
 * divided by the mean of the pixel means; sp: the splat sums, or NULL. */
static double sums_relative_noise(const pixel_sums *acc, const splat_sums *sp, size_t pixels,
                                  uint32_t spp)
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
        if (sp) {
            const double ss[3] = {sp[p].sum.r, sp[p].sum.g, sp[p].sum.b};
            const double sv[3] = {sp[p].var.r, sp[p].var.g, sp[p].var.b};
            for (int ch = 0; ch < 3; ch++) {
                mean += ss[ch] / spp;
                var += sv[ch] / ((double)spp * spp);
            }
        }
    }
    if (!(mean > 0.0))
        return var > 0.0 ? HUGE_VAL : 0.0;
    return sqrt(var / (3.0 * pixels)) / (mean / (3.0 * pixels));
}

/* What the caller's progress callback hears. */
typedef struct shell_progress {
    const render_plan *plan;
    dr_progress_event state;
    double start;
} shell_progress;

static void report(void *user, double fraction)
{
    shell_progress *sp = user;
    if (!sp->plan->progress)
        return;
    if (fraction > sp->state.fraction)
        sp->state.fraction = fraction;
    sp->state.seconds = base_clock_seconds() - sp->start;
    /* a round's end is not the step's: that is told after the last round */
    sp->state.last = sp->state.round == 0 && fraction >= 1.0;
    sp->plan->progress(sp->plan->progress_user, &sp->state);
}

/* The samples of the next round: noise ∝ 1/√spp predicts what the target
 * needs, +5 %, at most doubling per round, within the cap. */
static uint32_t next_round(uint32_t done, double noise, const cpu_rounds *rounds)
{
    double need = done * (noise / rounds->target_noise) * (noise / rounds->target_noise);
    double more = ceil(need * 1.05) - done;
    if (more < FIRST_ROUND_MIN)
        more = FIRST_ROUND_MIN;
    if (more > done)
        more = done;
    if (more > (double)(rounds->max_spp - done))
        more = (double)(rounds->max_spp - done);
    return (uint32_t)more;
}

/* The pixel loop: one pass, or rounds until the noise reaches the target. */
static dr_status run_pixels(shell_job *job, const cpu_rounds *rounds, cpu_outcome *o,
                            dr_error *err)
{
    const render_plan *plan = job->plan;
    const dr_scene_data *s = plan->scene;
    size_t pixels = (size_t)s->camera.width * s->camera.height;
    int rounds_mode = rounds->target_noise > 0.0;
    shell_progress sp = {plan, {0}, base_clock_seconds()};
    sp.state.stage = rounds_mode ? DR_PROGRESS_ROUND : DR_PROGRESS_PIXELS;
    sp.state.what = rounds_mode ? "sampling toward the noise target" : "rendering the pixels";
    sp.state.target_noise = rounds->target_noise;
    uint32_t done = 0;
    double noise = 0.0, start = base_clock_seconds(), last_round = 0.0;
    dr_status st = DR_OK;
    for (;;) {
        uint32_t count = done == 0 ? job->sampler.spp : next_round(done, noise, rounds);
        job->k0 = done;
        job->k1 = done + count;
        job->first_round = done == 0;
        if (rounds_mode)
            render_sampler_init(&job->sampler, count,
                                plan->sampler.seed ^ (0x9E3779B97F4A7C15ull * (done + 1u)));
        if (rounds_mode) {
            sp.state.round = o->rounds + 1;
            sp.state.spp = done;
            sp.state.round_spp = count;
            sp.state.noise = noise;
            sp.state.last_round_seconds = last_round;
            sp.state.fraction = 0.0;
        }
        double t0 = base_clock_seconds();
        st = render_rows_run(plan, s->camera.height, shell_row, job,
                             plan->progress ? report : NULL, &sp, err);
        if (st == DR_OK && atomic_load(&job->splat_failed))
            st = dr_error_set(err, DR_ERR_NOMEM, "%s: no memory for a row's splats", s->name);
        /* A ray Embree could not have traced was refused, not traced: an
         * image with such a pixel is not an image of the scene. */
        if (st == DR_OK)
            st = render_tracer_check(plan, job->tracer, plan->backend->info.name, err);
        if (st != DR_OK)
            return st;
        last_round = base_clock_seconds() - t0;
        done = job->k1;
        o->rounds++;
        if (!rounds_mode)
            break;
        noise = sums_relative_noise(job->acc, job->splat_acc, pixels, done);
        if (noise <= rounds->target_noise || done >= rounds->max_spp)
            break;
    }
    o->seconds = base_clock_seconds() - start;
    o->splat_seconds = 1e-9 * (double)atomic_load(&job->splat_ns);
    o->spp = done;
    if (rounds_mode) {
        for (size_t p = 0; p < pixels; p++)
            finish_pixel(job, p, &job->acc[p], done, job->splat ? &job->splat_acc[p] : NULL);
        o->relative_noise = noise;
        if (plan->progress) {
            sp.state.spp = done;
            sp.state.round_spp = 0;
            sp.state.noise = noise;
            sp.state.last_round_seconds = last_round;
            sp.state.fraction = 1.0;
            sp.state.seconds = base_clock_seconds() - sp.start;
            sp.state.last = 1;
            plan->progress(plan->progress_user, &sp.state);
        }
    }
    return DR_OK;
}

static dr_status shell_stats(const shell_job *job, const cpu_outcome *o, const dr_tracer *tracer,
                             dr_stats *stats, dr_error *err)
{
    dr_tracer_stats ts;
    dr_tracer_get_stats(tracer, &ts);
    dr_status st = dr_stats_set_number(stats, "render.pixel_seconds", o->seconds, err);
    if (st == DR_OK)
        st = dr_stats_set_number(stats, "render.build_seconds", ts.build_seconds, err);
    if (st == DR_OK)
        st = dr_stats_set_number(stats, "render.triangles", (double)ts.triangle_count, err);
    if (st == DR_OK)
        st = dr_stats_set_number(stats, "render.embree_peak_bytes", (double)ts.embree_peak_bytes,
                                 err);
    /* The rays: the backend's own count (its first counter) and the
     * pixel-centre rays the shell traced for the auxiliary layers. */
    uint64_t rays = atomic_load(&job->aux_rays);
    for (int c = 0; st == DR_OK && c < job->b->counter_count; c++) {
        double v = (double)o->counters[c];
        if (c == 0)
            v += (double)rays;
        st = dr_stats_set_number(stats, job->b->counter_names[c], v, err);
    }
    if (st == DR_OK && job->splat)
        st = dr_stats_set_number(stats, "render.splat_seconds", o->splat_seconds, err);
    if (st == DR_OK)
        st = dr_stats_set_number(stats, "render.rounds", o->rounds, err);
    if (st == DR_OK)
        st = dr_stats_set_number(stats, "render.relative_noise", o->relative_noise, err);
    return st;
}

/* The environment as the backend uses it: a light leaves out the sky's own
 * sun (the scene's light is the sun, docs/model.md §13) and gets its
 * importance-sampling table. */
static dr_status make_env(const render_plan *plan, cpu_env_use use, render_env *env,
                          render_env_sampler *sampler, dr_error *err)
{
    const dr_scene_data *s = plan->scene;
    dr_environment desc = s->environment;
    if (use == CPU_ENV_LIGHT)
        desc.sky.has_sun = 0;
    dr_status st = render_env_init(env, &desc, render_memory_left(s), err);
    if (st != DR_OK) {
        dr_error_prefix(err, "%s", s->name);
        return st;
    }
    if (use == CPU_ENV_LIGHT && (st = render_env_sampler_init(sampler, env, err)) != DR_OK)
        render_env_release(env);
    return st;
}

dr_status cpu_shell_render(const render_plan *plan, const cpu_backend *b, dr_image **out,
                           dr_stats *stats, dr_error *err)
{
    *out = NULL;
    const dr_scene_data *s = plan->scene;
    size_t pixels = (size_t)s->camera.width * s->camera.height;
    render_env env;
    render_env_sampler env_sampler = {0};
    dr_status st = make_env(plan, b->env_use, &env, &env_sampler, err);
    if (st != DR_OK)
        return st;
    void *ctx = calloc(1, b->context_size ? b->context_size : 1);
    dr_tracer *tracer = NULL;
    dr_image *r = NULL;
    shell_job job;
    memset(&job, 0, sizeof job);
    cpu_rounds rounds = {0.0, 0};
    int ctx_ready = 0;
    if (!ctx)
        st = dr_error_set(err, DR_ERR_NOMEM, "%s: no memory for the %s backend", s->name,
                          plan->backend->info.name);
    if (st == DR_OK)
        st = render_tracer_build(plan, &tracer, err);
    cpu_setup setup = {plan, &env, b->env_use == CPU_ENV_LIGHT ? &env_sampler : NULL, tracer};
    if (st == DR_OK && (st = b->init(ctx, &setup, &rounds, err)) == DR_OK)
        ctx_ready = 1;
    int rounds_mode = st == DR_OK && rounds.target_noise > 0.0;
    if (rounds_mode && plan->tiles)
        /* Rounds ask the rows again and measure the noise of the whole
         * image: a tile source hands each tile out once, and a process
         * renders only some tiles, so neither holds. */
        st = dr_error_set(err, DR_ERR_UNSUPPORTED,
                          "%s: target_noise needs the whole image in one process; rendering by "
                          "tiles (over MPI ranks) takes a fixed spp",
                          s->name);
    render_plan p = *plan;
    if (rounds_mode) {
        uint32_t first = plan->sampler.spp;
        if (first < FIRST_ROUND_MIN)
            first = FIRST_ROUND_MIN;
        if (first > rounds.max_spp)
            first = rounds.max_spp;
        render_sampler_init(&p.sampler, first, plan->sampler.seed);
    }
    job.splat = st == DR_OK && b->splat_items && b->splat_items(ctx) > 0;
    if (job.splat)
        st = cpu_splat_index_build(b, ctx, s->camera.height, render_memory_left(s), s->name,
                                   &job.splat_ix, err);
    /* Held to the scene's memory budget with the result: the per-pixel sums
     * of the rounds. */
    size_t host_planes = rounds_mode ? (sizeof(pixel_sums) + sizeof(float) - 1) / sizeof(float) : 0;
    if (rounds_mode && job.splat)
        host_planes += (sizeof(splat_sums) + sizeof(float) - 1) / sizeof(float);
    if (st == DR_OK)
        st = render_result_create(&p, host_planes, &r, &job.planes, err);
    if (st == DR_OK && rounds_mode && !(job.acc = calloc(pixels, sizeof *job.acc)))
        st = dr_error_set(err, DR_ERR_NOMEM, "%s: no memory for the sums of %zu pixels", s->name,
                          pixels);
    if (st == DR_OK && rounds_mode && job.splat &&
        !(job.splat_acc = calloc(pixels, sizeof *job.splat_acc)))
        st = dr_error_set(err, DR_ERR_NOMEM, "%s: no memory for the splat sums of %zu pixels",
                          s->name, pixels);
    cpu_outcome outcome;
    memset(&outcome, 0, sizeof outcome);
    if (st == DR_OK) {
        job.plan = &p;
        job.b = b;
        job.ctx = ctx;
        job.tracer = tracer;
        job.layers = (int)plan->backend->info.layer_count;
        job.sampler = p.sampler;
        job.centre_from_sample = !rounds_mode && p.sampler.spp == 1 && b->fills_centre_hits;
        for (int c = 0; c < CPU_MAX_COUNTERS; c++)
            atomic_init(&job.counters[c], 0);
        atomic_init(&job.aux_rays, 0);
        atomic_init(&job.splat_failed, 0);
        atomic_init(&job.splat_ns, 0);
        st = run_pixels(&job, &rounds, &outcome, err);
    }
    if (st == DR_OK) {
        for (int c = 0; c < b->counter_count; c++)
            outcome.counters[c] = atomic_load(&job.counters[c]);
        /* One pass: the noise from the stored planes (float); with a tile
         * source only this process's rows are there, and the layer that
         * puts the image together measures it again (src/mpi/). */
        if (!rounds_mode)
            outcome.relative_noise = render_result_relative_noise(r);
        char spp[32];
        snprintf(spp, sizeof spp, "%u", outcome.spp);
        st = dr_image_set_attribute(r, "dropref:spp", spp, err);
    }
    if (st == DR_OK && b->finish)
        st = b->finish(ctx, &outcome, r, stats, err);
    if (st == DR_OK && stats)
        st = shell_stats(&job, &outcome, tracer, stats, err);
    free(job.acc);
    free(job.splat_acc);
    cpu_splat_index_release(&job.splat_ix);
    if (ctx_ready && b->release)
        b->release(ctx);
    free(ctx);
    dr_tracer_destroy(tracer);
    if (b->env_use == CPU_ENV_LIGHT)
        render_env_sampler_release(&env_sampler);
    render_env_release(&env);
    if (st != DR_OK) {
        dr_image_destroy(r);
        return st;
    }
    *out = r;
    return DR_OK;
}
