/* pipeline_render.c — dr_gl_render: one pass per sample (the projection
 * jittered to the sample), the CPU composite of the peeled layers through
 * layer_stack_* (docs/model.md §9, the oracle's own rule) and the result
 * with the oracle's channels. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "image_budget.h"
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

/* Where composite_pass puts each pixel's terms: spp = 1 writes the one
 * pass's value into the result planes; spp > 1 adds it to double sums (as
 * the oracle accumulates), so that beauty = Σ term layers + background holds
 * for the means as it does for every sample. */
typedef struct term_target {
    float *(*planes)[3]; /* [TERM_COUNT][3], spp = 1 */
    double *sum;               /* [(q · 3 + c) · pixels + p], spp > 1 */
    size_t pixels;
} term_target;

/* Composites one pass (layers 0 .. layers_drawn − 1, a later layer is
 * absent) into the terms and the beauty sums; `covered` counts the samples
 * that met a droplet. */
static void composite_pass(const pl_pass_output *o, int width, int height, int shaded_layers,
                           int refract_env, const term_target *terms, double *beauty_sum,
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
                if (t[PL_TARGET_COVERAGE][g + 3] == 0.0f)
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
                double v[3] = {stack.term[q].r, stack.term[q].g, stack.term[q].b};
                for (int c = 0; c < 3; c++) {
                    if (terms->sum)
                        terms->sum[((size_t)q * 3 + (size_t)c) * terms->pixels + p] += v[c];
                    else
                        terms->planes[q][c][p] = (float)v[c];
                    b[c] += v[c];
                }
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

/* depth.Z, normal, id, layers.count from the pixel-centre pass (§11);
 * layers from layers_drawn on are absent. */
static void aux_layers(const pl_pass_output *o, int width, int height, const result_planes *pl)
{
    for (int gy = 0; gy < height; gy++) {
        int j = height - 1 - gy;
        for (int i = 0; i < width; i++) {
            size_t g = ((size_t)gy * (size_t)width + (size_t)i) * 4;
            size_t p = (size_t)j * (size_t)width + (size_t)i;
            int count = 0;
            for (int k = 0; k < o->layers_drawn; k++) {
                if (o->layer[k][PL_TARGET_COVERAGE][g + 3] == 0.0f)
                    break;
                count++;
            }
            if (count > 0) {
                pl->depth[p] = o->layer[0][PL_TARGET_DEPTH][g + 3];
                for (int c = 0; c < 3; c++)
                    pl->normal[c][p] = o->layer[0][PL_TARGET_NORMAL][g + (size_t)c];
                pl->id[p] = o->layer[0][PL_TARGET_ID][g + 3];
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

/* Every target is a texture of the image's size, drawn through a viewport
 * of that size: refuse an image the implementation cannot hold before
 * allocating anything (GL would fail, or clamp the viewport silently). */
static dr_status check_image_size(const dr_scene_data *s, const gl_context *ctx, dr_error *err)
{
    const gl_limits *lim = gl_context_limits(ctx);
    const struct {
        GLint limit_w, limit_h;
        const char *name;
    } limits[] = {
        {lim->max_texture_size, lim->max_texture_size, "GL_MAX_TEXTURE_SIZE"},
        {lim->max_renderbuffer_size, lim->max_renderbuffer_size, "GL_MAX_RENDERBUFFER_SIZE"},
        {lim->max_viewport_dims[0], lim->max_viewport_dims[1], "GL_MAX_VIEWPORT_DIMS"},
    };
    uint32_t w = s->camera.width, h = s->camera.height;
    for (size_t i = 0; i < sizeof limits / sizeof limits[0]; i++)
        if (w > (uint32_t)limits[i].limit_w || h > (uint32_t)limits[i].limit_h)
            return dr_error_set(err, DR_ERR_UNSUPPORTED,
                                "%s: the image is %ux%u pixels; the GL path's targets on %s can be at "
                                "most %dx%d (%s)",
                                s->name, (unsigned)w, (unsigned)h, gl_context_renderer(ctx),
                                (int)limits[i].limit_w, (int)limits[i].limit_h, limits[i].name);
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
    if ((st = check_image_size(s, ctx, err)) != DR_OK) {
        gl_context_destroy(ctx);
        return st;
    }

    render_env env;
    if ((st = render_env_init(&env, &s->environment, render_memory_left(s), err)) != DR_OK) {
        dr_error_prefix(err, "%s", s->name);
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
    double *beauty_sum = NULL, *beauty_sq = NULL, *term_sum = NULL;
    uint32_t *covered = NULL;
    st = pl_frame_create(&frame, s, &env, &perm, hook, !desc->no_cull, !desc->no_cascade,
                         sampler.spp > 1, lim->max_tess_gen_level, err);
    if (st != DR_OK) {
        dr_error_prefix(err, "%s", s->name);
        goto done;
    }
    int w = frame.width, h = frame.height;
    size_t pixels = (size_t)w * (size_t)h;
    /* Host memory: the result, the double sums below and the read-back
     * targets, held to the scene's budget before they are allocated. */
    size_t host_planes = result_plane_count(sampler.spp) + 6 +
                         (sampler.spp > 1 ? 6 + 6 * (size_t)TERM_COUNT : 0) + 1 +
                         pl_pass_output_planes(frame.layers, frame.shaded_layers);
    if ((st = render_image_budget(s, host_planes, "GL", err)) != DR_OK)
        goto done;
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
    term_sum = sampler.spp > 1 ? calloc(pixels * 3 * TERM_COUNT, sizeof *term_sum) : NULL;
    covered = calloc(pixels, sizeof *covered);
    if (result_add_planes(r, sampler.spp, &pl) != DR_OK || !beauty_sum ||
        (sampler.spp > 1 && (!beauty_sq || !term_sum)) || !covered ||
        pl_pass_output_alloc(&po, w, h, frame.layers, frame.shaded_layers) != DR_OK ||
        !add_metadata(r, s, &sampler, perm.pole_axis, desc, ctx)) {
        st = dr_error_set(err, DR_ERR_NOMEM, "%s: no memory for a %dx%d image with %d layers", s->name, w,
                          h, frame.layers);
        goto done;
    }
    for (int k = 0; options && k < options->warmup; k++) {
        dr_gl_stats scratch;
        memset(&scratch, 0, sizeof scratch);
        if ((st = pl_frame_run_pass(&frame, &po, &scratch, PL_PASS_TERMS | PL_PASS_AUX, 0, NULL, err)) !=
            DR_OK)
            goto done;
    }
    term_target terms = {pl.term, term_sum, pixels};
    int peels = 0;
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
        unsigned what = (centre ? PL_PASS_AUX : 0u) | (centre && sampler.spp > 1 ? 0u : PL_PASS_TERMS);
        if ((st = pl_frame_run_pass(&frame, &po, &stats, what, centre, desc->kept_mask, err)) != DR_OK) {
            dr_error_prefix(err, "%s", s->name);
            goto done;
        }
        if (po.peels > peels)
            peels = po.peels;
        double c0 = now_ms();
        if (what & PL_PASS_TERMS)
            composite_pass(&po, w, h, frame.shaded_layers, refract_env, &terms, beauty_sum, beauty_sq,
                           covered);
        if (centre)
            aux_layers(&po, w, h, &pl);
        stats.composite_ms += now_ms() - c0;
    }
    double c0 = now_ms();
    for (size_t p = 0; p < pixels; p++) {
        /* spp = 1 wrote the terms already; the round trip through double is exact. */
        dr_rgb term_sums[TERM_COUNT];
        for (int t = 0; t < TERM_COUNT; t++) {
            double v[3];
            for (int c = 0; c < 3; c++)
                v[c] = term_sum ? term_sum[((size_t)t * 3 + (size_t)c) * pixels + p] : (double)pl.term[t][c][p];
            term_sums[t] = (dr_rgb){v[0], v[1], v[2]};
        }
        const double *bs = beauty_sum + 3 * p;
        dr_rgb bsum = {bs[0], bs[1], bs[2]}, bsq = {0.0, 0.0, 0.0};
        if (beauty_sq)
            bsq = (dr_rgb){beauty_sq[3 * p], beauty_sq[3 * p + 1], beauty_sq[3 * p + 2]};
        result_finish_pixel(&pl, p, sampler.spp, term_sums, bsum, bsq, covered[p]);
    }
    stats.composite_ms += now_ms() - c0;
    /* The peels actually drawn (the most in one pass): peeling stops at the
     * first peel that draws nothing. */
    stats.layers = peels;
    stats.shaded_layers = frame.shaded_layers < peels ? frame.shaded_layers : peels;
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
    free(term_sum);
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
