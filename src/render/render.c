/* render.c — dr_render: the pixel loop (docs/model.md §11), its threads and
 * its progress. Each pixel is a pure function of the scene and its
 * coordinates; rows are handed out by an atomic counter, so any number of
 * threads produce the same bits. */
#include <math.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "dropref/dr_optics.h"
#include "image_budget.h"
#include "opaque.h"
#include "render_internal.h"
#include "result.h"
#include "result_finite.h"
#include "rgb.h"

enum { MAX_THREADS = 256 };

typedef struct render_job {
    const render_ctx *ctx;
    result_planes planes;
    atomic_uint next_row;
    atomic_uint rows_done;
    uint32_t width, height;
} render_job;

static double now_seconds(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Depth, normal, id and layer count from what the pixel-centre ray meets
 * (§11). */
static void store_aux(const render_ctx *c, const dr_ray *ray, const ray_hits *h, size_t p,
                      const result_planes *pl)
{
    const dr_camera *cam = &c->scene->camera;
    double t = INFINITY;
    dr_vec3 n = {0.0, 0.0, 0.0};
    if (h->count > 0) {
        t = h->hits[0].t;
        n = h->hits[0].normal;
    } else if (h->hit_opaque) {
        t = h->opaque.t;
        n = opaque_facing_normal(h->opaque.normal, ray->dir);
    }
    double depth = cam->far_plane;
    if (isfinite(t)) {
        double along = ray->dir.x * c->forward.x + ray->dir.y * c->forward.y + ray->dir.z * c->forward.z;
        depth = cam->type == DR_CAMERA_ORTHOGRAPHIC ? cam->near_plane + t : t * along;
    }
    pl->depth[p] = (float)depth;
    pl->normal[0][p] = (float)n.x;
    pl->normal[1][p] = (float)n.y;
    pl->normal[2][p] = (float)n.z;
    pl->id[p] = h->count > 0 ? (float)h->hits[0].droplet : -1.0f;
    pl->layer_count[p] = (float)h->count;
}

static void render_pixel(const render_ctx *c, uint32_t i, uint32_t j, const result_planes *pl)
{
    uint32_t width = c->scene->camera.width;
    size_t p = (size_t)j * width + i;
    uint32_t spp = c->sampler.spp;
    dr_rgb sum[TERM_COUNT];
    memset(sum, 0, sizeof sum);
    dr_rgb beauty_sum = rgb_all(0.0), beauty_sq = rgb_all(0.0);
    uint32_t covered = 0;
    ray_hits hits;
    /* At 1 spp the sample is the pixel centre: one trace of all K layers
     * serves both the shading and the auxiliary layers. */
    int layers = spp == 1 ? c->layers : shading_layers(c);
    for (uint32_t k = 0; k < spp; k++) {
        double ox, oy;
        render_sampler_offset(&c->sampler, p, k, &ox, &oy);
        dr_ray ray = render_primary_ray(c, i + ox, j + oy);
        trace_ray(c, &ray, layers, &hits);
        ray_radiance rr;
        composite_ray(c, &ray, &hits, &rr);
        dr_rgb b = rgb_all(0.0);
        for (int t = 0; t < TERM_COUNT; t++) {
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
        dr_ray centre = render_primary_ray(c, i + 0.5, j + 0.5);
        trace_ray(c, &centre, c->layers, &hits);
        store_aux(c, &centre, &hits, p, pl);
    }
}

static void *render_worker(void *arg)
{
    render_job *job = arg;
    for (;;) {
        uint32_t j = atomic_fetch_add(&job->next_row, 1u);
        if (j >= job->height)
            break;
        for (uint32_t i = 0; i < job->width; i++)
            render_pixel(job->ctx, i, j, &job->planes);
        atomic_fetch_add(&job->rows_done, 1u);
    }
    return NULL;
}

static dr_status add_metadata(dr_render_result *r, const dr_scene_data *s, const render_ctx *c)
{
    char buf[512];
    dr_effects_describe(s->effects, buf, sizeof buf);
    int ok = result_add_attr(r, "dropref:effects", buf);
    ok = ok && result_add_attr(r, "dropref:scene_hash", s->hash_hex);
    snprintf(buf, sizeof buf, "%u", c->sampler.spp);
    ok = ok && result_add_attr(r, "dropref:spp", buf);
    snprintf(buf, sizeof buf, "%llu", (unsigned long long)c->sampler.seed);
    ok = ok && result_add_attr(r, "dropref:seed", buf);
    ok = ok && result_add_attr(r, "dropref:version", DROPREF_VERSION);
    ok = ok && result_add_attr(r, "dropref:backend", "model");
    ok = ok && result_add_attr(r, "dropref:silhouette",
                               c->silhouette.mode == DR_SILHOUETTE_EXACT ? "exact" : "hemisphere");
    ok = ok && result_add_attr(r, "dropref:hemisphere_pole",
                               c->silhouette.pole == DR_POLE_EYE ? "eye" : "axis");
    snprintf(buf, sizeof buf, "%d", c->layers);
    ok = ok && result_add_attr(r, "dropref:layers", buf);
    ok = ok && result_add_attr(r, "dropref:scene", s->name);
    return ok ? DR_OK : DR_ERR_NOMEM;
}

static int online_cores(void)
{
    long n = sysconf(_SC_NPROCESSORS_ONLN);
    return n > 0 ? (int)n : 1;
}

static dr_status build_tracer(const dr_scene_data *s, dr_tracer **tracer, dr_error *err)
{
    dr_mesh *meshes = NULL;
    if (s->object_count) {
        meshes = malloc(s->object_count * sizeof *meshes);
        if (!meshes)
            return dr_error_set(err, DR_ERR_NOMEM, "%s: no memory for %zu meshes", s->name,
                                s->object_count);
        for (size_t i = 0; i < s->object_count; i++)
            meshes[i] = s->objects[i].mesh;
    }
    dr_tracer_desc td = {0};
    td.droplets = s->droplets;
    td.droplet_count = s->droplet_count;
    td.meshes = meshes;
    td.mesh_count = s->object_count;
    dr_status st = dr_tracer_create(&td, tracer, err);
    free(meshes); /* the tracer keeps its own copy */
    if (st != DR_OK)
        dr_error_prefix(err, "%s", s->name);
    return st;
}

static void init_context(render_ctx *c, const dr_render_desc *desc, const dr_scene_data *s)
{
    c->scene = s;
    c->forward = dr_camera_forward(&s->camera);
    dr_camera_rays_init(&s->camera, &c->rays);
    c->layers = (int)s->render.layers;
    int mode = desc->silhouette == DR_RENDER_SILHOUETTE_SCENE
                   ? (s->render.silhouette == DR_SCENE_SILHOUETTE_HEMISPHERE)
                   : desc->silhouette == DR_RENDER_SILHOUETTE_HEMISPHERE;
    c->silhouette.mode = mode ? DR_SILHOUETTE_HEMISPHERE : DR_SILHOUETTE_EXACT;
    /* The pole (docs/model.md §3): toward the eye in perspective, toward the
     * viewer along the view axis in orthographic or on request. */
    dr_vec3 back = {-c->forward.x, -c->forward.y, -c->forward.z};
    int axis = s->camera.type == DR_CAMERA_ORTHOGRAPHIC ||
               s->render.hemisphere_pole == DR_SCENE_POLE_VIEW_AXIS;
    c->silhouette.pole = axis ? DR_POLE_AXIS : DR_POLE_EYE;
    c->silhouette.eye = s->camera.position;
    c->silhouette.axis = back;
    c->model.liquid = &s->liquid;
    c->model.light_dir = s->light.direction;
    c->model.light_rgb = s->light.intensity;
    c->model.effects = s->effects;
    c->model.entry_iterations = DR_ENTRY_EXACT;
    c->model.env = &c->env;
    render_sampler_init(&c->sampler, desc->spp ? desc->spp : s->render.spp,
                        desc->override_seed ? desc->seed : s->render.seed);
}

static dr_status run_threads(render_job *job, int threads, const dr_render_desc *desc, dr_error *err)
{
    pthread_t tid[MAX_THREADS];
    int started = 0;
    for (; started < threads; started++)
        if (pthread_create(&tid[started], NULL, render_worker, job) != 0)
            break;
    if (started == 0)
        return dr_error_set(err, DR_ERR_BACKEND, "%s: could not start a render thread",
                            job->ctx->scene->name);
    /* Fewer threads than asked still give the same image, only slower. */
    while (desc->progress && atomic_load(&job->rows_done) < job->height) {
        desc->progress(desc->progress_user, (double)atomic_load(&job->rows_done) / job->height);
        struct timespec pause = {0, 100000000L};
        nanosleep(&pause, NULL);
    }
    for (int t = 0; t < started; t++)
        pthread_join(tid[t], NULL);
    if (desc->progress)
        desc->progress(desc->progress_user, 1.0);
    return DR_OK;
}

dr_status dr_render(const dr_render_desc *desc, dr_render_result **out, dr_error *err)
{
    *out = NULL;
    if (!desc || !desc->scene)
        return dr_error_set(err, DR_ERR_INVALID, "render: no scene given");
    if (desc->threads < 0 || desc->threads > MAX_THREADS)
        return dr_error_set(err, DR_ERR_INVALID, "render: threads must be in [0, %d] (got %d)",
                            MAX_THREADS, desc->threads);
    const dr_scene_data *s = dr_scene_get(desc->scene);
    render_ctx ctx;
    memset(&ctx, 0, sizeof ctx);
    init_context(&ctx, desc, s);

    dr_status st = render_image_budget(s, result_plane_count(ctx.sampler.spp), "model", err);
    if (st != DR_OK)
        return st;
    dr_render_result *r = calloc(1, sizeof *r);
    if (!r)
        return dr_error_set(err, DR_ERR_NOMEM, "render: no memory");
    r->width = (int)s->camera.width;
    r->height = (int)s->camera.height;
    result_planes planes;
    st = result_add_planes(r, ctx.sampler.spp, &planes);
    if (st != DR_OK) {
        /* The message reads the result: set it before the result goes. */
        dr_error_set(err, st, "%s: no memory for a %dx%d image", s->name, r->width, r->height);
        dr_render_result_destroy(r);
        return st;
    }
    if ((st = add_metadata(r, s, &ctx)) != DR_OK) {
        dr_render_result_destroy(r);
        return dr_error_set(err, st, "%s: no memory for the image metadata", s->name);
    }
    if ((st = render_env_init(&ctx.env, &s->environment, render_memory_left(s), err)) != DR_OK) {
        dr_error_prefix(err, "%s", s->name);
        dr_render_result_destroy(r);
        return st;
    }
    dr_tracer *tracer = NULL;
    if ((st = build_tracer(s, &tracer, err)) != DR_OK) {
        render_env_release(&ctx.env);
        dr_render_result_destroy(r);
        return st;
    }
    ctx.tracer = tracer;

    render_job job;
    job.ctx = &ctx;
    job.planes = planes;
    atomic_init(&job.next_row, 0u);
    atomic_init(&job.rows_done, 0u);
    job.width = s->camera.width;
    job.height = s->camera.height;
    int threads = desc->threads ? desc->threads : online_cores();
    if (threads > MAX_THREADS)
        threads = MAX_THREADS; /* more cores than that: the rest stay idle */

    double start = now_seconds();
    st = run_threads(&job, threads, desc, err);
    double seconds = now_seconds() - start;

    dr_tracer_stats ts;
    dr_tracer_get_stats(tracer, &ts);
    r->stats.seconds = seconds;
    r->stats.build_seconds = ts.build_seconds;
    r->stats.rays = (uint64_t)job.width * job.height * (ctx.sampler.spp + 1u);
    r->stats.droplets = ts.droplet_count;
    r->stats.triangles = ts.triangle_count;
    r->stats.embree_peak_bytes = ts.embree_peak_bytes;
    r->stats.threads = threads;
    r->stats.spp = ctx.sampler.spp;
    dr_tracer_destroy(tracer);
    render_env_release(&ctx.env);
    if (st == DR_OK)
        st = result_check_finite(r, s->name, err);
    if (st != DR_OK) {
        dr_render_result_destroy(r);
        return st;
    }
    *out = r;
    return DR_OK;
}
