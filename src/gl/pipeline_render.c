/* pipeline_render.c — dr_gl_render: one pass per sample (the projection
 * jittered to the sample), the CPU composite of the peeled layers through
 * layer_stack_* (docs/model.md §9, the oracle's own rule) and the result
 * with the oracle's channels. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "layer_composite.h"
#include "pipeline_internal.h"
#include "result.h"
#include "sampler.h"

static double now_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return 1e3 * (double)ts.tv_sec + 1e-6 * (double)ts.tv_nsec;
}

static int add_metadata(dr_render_result *r, const dr_scene_data *s, const render_sampler *smp,
                        int pole_axis, const dr_gl_render_desc *desc, const gl_context *ctx)
{
    char buf[512];
    dr_effects_describe(s->effects, buf, sizeof buf);
    int ok = result_add_attr(r, "dropref:effects", buf);
    ok = ok && result_add_attr(r, "dropref:scene_hash", s->hash_hex);
    snprintf(buf, sizeof buf, "%u", smp->spp);
    ok = ok && result_add_attr(r, "dropref:spp", buf);
    snprintf(buf, sizeof buf, "%llu", (unsigned long long)smp->seed);
    ok = ok && result_add_attr(r, "dropref:seed", buf);
    ok = ok && result_add_attr(r, "dropref:version", DROPREF_VERSION);
    ok = ok && result_add_attr(r, "dropref:backend", "gl");
    ok = ok && result_add_attr(r, "dropref:silhouette", "hemisphere");
    ok = ok && result_add_attr(r, "dropref:hemisphere_pole", pole_axis ? "axis" : "eye");
    snprintf(buf, sizeof buf, "%u", s->render.layers);
    ok = ok && result_add_attr(r, "dropref:layers", buf);
    ok = ok && result_add_attr(r, "dropref:scene", s->name);
    ok = ok && result_add_attr(r, "dropref:gl_renderer", gl_context_renderer(ctx));
    ok = ok && result_add_attr(r, "dropref:gl_version", gl_context_version(ctx));
    snprintf(buf, sizeof buf, "cull=%s,cascade=%s,normal=%s", desc->no_cull ? "off" : "on",
             desc->no_cascade ? "off" : "on", desc->exact_normal ? "exact" : "interpolated");
    ok = ok && result_add_attr(r, "dropref:gl_options", buf);
    return ok;
}

/* Composites one pass into the per-term sums (image row order) and returns
 * nothing; `covered` counts the samples that met a droplet. */
static void composite_pass(const pl_pass_output *o, int width, int height, int shaded_layers,
                           int refract_env, float *sum[TERM_COUNT][3], double *beauty_sum,
                           double *beauty_sq, uint32_t *covered)
{
    for (int gy = 0; gy < height; gy++) {
        int j = height - 1 - gy; /* GL row gy is image row j */
        for (int i = 0; i < width; i++) {
            size_t g = ((size_t)gy * (size_t)width + (size_t)i) * 4;
            size_t p = (size_t)j * (size_t)width + (size_t)i;
            layer_stack stack;
            layer_stack_begin(&stack, refract_env);
            int hit = 0;
            for (int k = 0; k < o->layers_drawn && k < shaded_layers; k++) {
                float *const *t = o->layer[k];
                if (t[5][g + 3] == 0.0f)
                    break; /* peeling: no layer k means no layer k + 1 */
                dr_rgb term[TERM_COUNT];
                for (int q = 0; q < TERM_BACKGROUND; q++) {
                    term[q].r = t[q][g];
                    term[q].g = t[q][g + 1];
                    term[q].b = t[q][g + 2];
                }
                term[TERM_BACKGROUND].r = term[TERM_BACKGROUND].g = term[TERM_BACKGROUND].b = 0.0;
                dr_rgb tau = {t[0][g + 3], t[1][g + 3], t[2][g + 3]};
                layer_stack_add(&stack, term, tau);
                hit = 1;
            }
            if (!layer_stack_opaque(&stack)) {
                dr_rgb bg = {o->opaque_color[g], o->opaque_color[g + 1], o->opaque_color[g + 2]};
                layer_stack_end(&stack, bg);
            }
            double b[3] = {0.0, 0.0, 0.0};
            for (int q = 0; q < TERM_COUNT; q++) {
                sum[q][0][p] += (float)stack.term[q].r;
                sum[q][1][p] += (float)stack.term[q].g;
                sum[q][2][p] += (float)stack.term[q].b;
                b[0] += stack.term[q].r;
                b[1] += stack.term[q].g;
                b[2] += stack.term[q].b;
            }
            for (int c = 0; c < 3; c++) {
                beauty_sum[3 * p + (size_t)c] += b[c];
                if (beauty_sq)
                    beauty_sq[3 * p + (size_t)c] += b[c] * b[c];
            }
            covered[p] += (uint32_t)hit;
        }
    }
}

/* depth.Z, normal, id, layers.count from the pixel-centre pass (§11). */
static void aux_layers(const pl_pass_output *o, int width, int height, const result_planes *pl)
{
    for (int gy = 0; gy < height; gy++) {
        int j = height - 1 - gy;
        for (int i = 0; i < width; i++) {
            size_t g = ((size_t)gy * (size_t)width + (size_t)i) * 4;
            size_t p = (size_t)j * (size_t)width + (size_t)i;
            int count = 0;
            for (int k = 0; k < o->layers_drawn; k++) {
                if (o->layer[k][5][g + 3] == 0.0f)
                    break;
                count++;
            }
            if (count > 0) {
                pl->depth[p] = o->layer[0][3][g + 3];
                for (int c = 0; c < 3; c++)
                    pl->normal[c][p] = o->layer[0][PL_TARGET_NORMAL][g + (size_t)c];
                pl->id[p] = o->layer[0][4][g + 3];
            } else {
                pl->depth[p] = o->opaque_color[g + 3];
                for (int c = 0; c < 3; c++)
                    pl->normal[c][p] = o->opaque_normal[g + (size_t)c];
                pl->id[p] = -1.0f;
            }
            pl->layer_count[p] = (float)count;
        }
    }
}

static dr_status check_desc(const dr_gl_render_desc *desc, dr_error *err)
{
    if (!desc || !desc->scene)
        return dr_error_set(err, DR_ERR_INVALID, "GL render: no scene given");
    const dr_scene_data *s = dr_scene_get(desc->scene);
    /* The scene's silhouette setting is the oracle's; the GL path always
     * draws hemispheres (docs/model.md §12). Only an explicit request for
     * the exact outline is refused. */
    if (desc->silhouette == DR_RENDER_SILHOUETTE_EXACT)
        return dr_error_set(err, DR_ERR_UNSUPPORTED,
                            "%s: the GL path draws tessellated hemispheres; silhouette \"exact\" is "
                            "only available with the model backend",
                            s->name);
    if (desc->silhouette != DR_RENDER_SILHOUETTE_SCENE && desc->silhouette != DR_RENDER_SILHOUETTE_HEMISPHERE)
        return dr_error_set(err, DR_ERR_INVALID, "GL render: unknown silhouette %d", (int)desc->silhouette);
    if (s->render.layers > DR_GL_MAX_LAYERS)
        return dr_error_set(err, DR_ERR_UNSUPPORTED,
                            "%s: render.layers = %u, the GL path peels at most %d layers", s->name,
                            s->render.layers, DR_GL_MAX_LAYERS);
    if (s->droplet_count > (size_t)1 << 24)
        return dr_error_set(err, DR_ERR_UNSUPPORTED,
                            "%s: %zu droplets; the GL path's id layer is exact up to 2^24", s->name,
                            s->droplet_count);
    return DR_OK;
}

dr_status pl_render(const dr_gl_render_desc *desc, const pl_render_options *options,
                    dr_render_result **out, dr_error *err)
{
    const pl_geometry_hook *hook = options ? options->hook : NULL;
    double start = now_ms();
    *out = NULL;
    dr_status st = check_desc(desc, err);
    if (st != DR_OK)
        return st;
    const dr_scene_data *s = dr_scene_get(desc->scene);
    dr_gl_stats stats;
    memset(&stats, 0, sizeof stats);
    render_sampler sampler;
    render_sampler_init(&sampler, desc->spp ? desc->spp : s->render.spp,
                        desc->override_seed ? desc->seed : s->render.seed);

    gl_context_desc cd = {4, 0, desc->debug};
    gl_context *ctx = NULL;
    if ((st = gl_context_create(&cd, &ctx, err)) != DR_OK) {
        dr_error_prefix(err, "%s: GL path", s->name);
        return st;
    }
    const gl_limits *lim = gl_context_limits(ctx);
    if (lim->max_draw_buffers < PL_LAYER_TARGETS || lim->max_color_attachments < PL_LAYER_TARGETS) {
        gl_context_destroy(ctx);
        return dr_error_set(err, DR_ERR_UNSUPPORTED,
                            "%s: the GL path needs %d colour attachments and draw buffers; %s has %d and %d",
                            s->name, PL_LAYER_TARGETS, gl_context_renderer(ctx),
                            lim->max_color_attachments, lim->max_draw_buffers);
    }
    if (lim->max_tess_gen_level < 1) {
        gl_context_destroy(ctx);
        return dr_error_set(err, DR_ERR_UNSUPPORTED, "%s: %s has no tessellation (GL_MAX_TESS_GEN_LEVEL 0)",
                            s->name, gl_context_renderer(ctx));
    }

    render_env env;
    if ((st = render_env_init(&env, &s->environment, err)) != DR_OK) {
        gl_context_destroy(ctx);
        return st;
    }
    pl_permutation perm;
    memset(&perm, 0, sizeof perm);
    perm.ortho = s->camera.type == DR_CAMERA_ORTHOGRAPHIC;
    perm.pole_axis = perm.ortho || s->render.hemisphere_pole == DR_SCENE_POLE_VIEW_AXIS;
    perm.env_type = s->environment.type == DR_ENVIRONMENT_CUBEMAP   ? 1
                    : s->environment.type == DR_ENVIRONMENT_LATLONG ? 2
                    : s->environment.type == DR_ENVIRONMENT_SKY     ? 3
                                                                    : 0;
    perm.exact_normal = desc->exact_normal != 0;
    perm.lod_cull = 1;
    perm.effects = s->effects;

    dr_render_result *r = NULL;
    pl_frame frame;
    pl_pass_output po;
    memset(&po, 0, sizeof po);
    double *beauty_sum = NULL, *beauty_sq = NULL;
    uint32_t *covered = NULL;
    st = pl_frame_create(&frame, s, &env, &perm, hook, !desc->no_cull, !desc->no_cascade,
                         lim->max_tess_gen_level, err);
    if (st != DR_OK) {
        dr_error_prefix(err, "%s", s->name);
        goto done;
    }
    int w = frame.width, h = frame.height;
    size_t pixels = (size_t)w * (size_t)h;
    r = calloc(1, sizeof *r);
    if (!r) {
        st = dr_error_set(err, DR_ERR_NOMEM, "GL render: no memory");
        goto done;
    }
    r->width = w;
    r->height = h;
    result_planes pl;
    beauty_sum = calloc(pixels * 3, sizeof *beauty_sum);
    beauty_sq = sampler.spp > 1 ? calloc(pixels * 3, sizeof *beauty_sq) : NULL;
    covered = calloc(pixels, sizeof *covered);
    if (result_add_planes(r, sampler.spp, &pl) != DR_OK || !beauty_sum || (sampler.spp > 1 && !beauty_sq) ||
        !covered || pl_pass_output_alloc(&po, w, h, frame.layers) != DR_OK ||
        !add_metadata(r, s, &sampler, perm.pole_axis, desc, ctx)) {
        st = dr_error_set(err, DR_ERR_NOMEM, "%s: no memory for a %dx%d image with %d layers", s->name, w,
                          h, frame.layers);
        goto done;
    }
    for (int k = 0; options && k < options->warmup; k++) {
        dr_gl_stats scratch;
        memset(&scratch, 0, sizeof scratch);
        if ((st = pl_frame_run_pass(&frame, &po, &scratch, 0, NULL, err)) != DR_OK)
            goto done;
    }
    stats.setup_ms = now_ms() - start;
    int refract_env = (s->effects & DR_EFFECT_ENV_REFRACTION) != 0;
    /* spp = 1: the one pass is the pixel centre and gives every layer.
     * spp > 1: one jittered pass per sample, then the centre pass for the
     * auxiliary layers. GL jitters the whole image at once: each pass uses
     * the oracle's stratum and the jitter the oracle gives pixel 0. */
    uint32_t passes = sampler.spp > 1 ? sampler.spp + 1 : 1;
    for (uint32_t k = 0; k < passes; k++) {
        int centre = k == passes - 1;
        double ox = 0.5, oy = 0.5;
        if (!(centre && sampler.spp > 1))
            render_sampler_offset(&sampler, 0, k, &ox, &oy);
        pl_frame_set_sample(&frame, ox, oy);
        if ((st = pl_frame_run_pass(&frame, &po, &stats, centre, desc->kept_mask, err)) != DR_OK) {
            dr_error_prefix(err, "%s", s->name);
            goto done;
        }
        double c0 = now_ms();
        if (!(centre && sampler.spp > 1))
            composite_pass(&po, w, h, frame.shaded_layers, refract_env, pl.term, beauty_sum, beauty_sq,
                           covered);
        if (centre)
            aux_layers(&po, w, h, &pl);
        stats.composite_ms += now_ms() - c0;
    }
    double c0 = now_ms();
    double inv = 1.0 / sampler.spp;
    for (size_t p = 0; p < pixels; p++) {
        for (int t = 0; t < TERM_COUNT; t++)
            for (int c = 0; c < 3; c++)
                pl.term[t][c][p] = (float)((double)pl.term[t][c][p] * inv);
        for (int c = 0; c < 3; c++) {
            double m = beauty_sum[3 * p + (size_t)c] * inv;
            pl.beauty[c][p] = (float)m;
            if (beauty_sq) {
                double var = (beauty_sq[3 * p + (size_t)c] - sampler.spp * m * m) / (sampler.spp - 1.0);
                pl.variance[c][p] = (float)(var > 0.0 ? var / sampler.spp : 0.0);
            }
        }
        pl.beauty[3][p] = (float)(covered[p] * inv);
    }
    stats.composite_ms += now_ms() - c0;
    stats.layers = frame.layers;
    stats.shaded_layers = frame.shaded_layers;
    stats.droplets = s->droplet_count;
    stats.level_cap = lim->max_tess_gen_level;
    stats.passes = passes;
    snprintf(stats.renderer, sizeof stats.renderer, "%s", gl_context_renderer(ctx));
    snprintf(stats.version, sizeof stats.version, "%s", gl_context_version(ctx));
    r->stats.droplets = s->droplet_count;
    r->stats.spp = sampler.spp;
    r->stats.threads = 1;
    r->stats.rays = (uint64_t)pixels * passes;
    st = DR_OK;
done:
    if (frame.scene)
        pl_frame_destroy(&frame);
    pl_pass_output_free(&po);
    free(beauty_sum);
    free(beauty_sq);
    free(covered);
    render_env_release(&env);
    gl_context_destroy(ctx);
    stats.total_ms = now_ms() - start;
    if (st != DR_OK) {
        dr_render_result_destroy(r);
        return st;
    }
    r->stats.seconds = stats.total_ms * 1e-3;
    if (desc->stats)
        *desc->stats = stats;
    *out = r;
    return DR_OK;
}

dr_status dr_gl_render(const dr_gl_render_desc *desc, dr_render_result **out, dr_error *err)
{
    return pl_render(desc, NULL, out, err);
}
