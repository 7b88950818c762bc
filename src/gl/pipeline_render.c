/* pipeline_render.c — the GL backend: what the context must offer, the
 * permutation a scene needs, then one pass per sample (the projection
 * jittered to the sample) composited on the CPU (pipeline_composite.c) into
 * the result the render plan describes. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base_clock.h"
#include "pipeline_internal.h"

/* What the GL path can draw at all, whatever the context (checked before a
 * context is made). */
static dr_status check_scene(const dr_scene_data *s, dr_error *err)
{
    if (s->render.layers > DR_GL_MAX_LAYERS)
        return dr_error_set(err, DR_ERR_UNSUPPORTED,
                            "%s: render.layers = %u, the GL path peels at most %d layers", s->name,
                            s->render.layers, DR_GL_MAX_LAYERS);
    if (s->droplet_count > (size_t)DR_GL_ID_EXACT_LIMIT)
        return dr_error_set(err, DR_ERR_UNSUPPORTED,
                            "%s: %zu droplets; the GL path's id layer is exact up to 2^24", s->name,
                            s->droplet_count);
    return DR_OK;
}

/* What the context must offer: the colour attachments of a droplet layer,
 * tessellation, and targets of the image's size (GL would fail, or clamp
 * the viewport silently). */
static dr_status check_context(const dr_scene_data *s, const gl_context *ctx, dr_error *err)
{
    const gl_limits *lim = gl_context_limits(ctx);
    if (lim->max_draw_buffers < PL_LAYER_TARGETS || lim->max_color_attachments < PL_LAYER_TARGETS)
        return dr_error_set(err, DR_ERR_UNSUPPORTED,
                            "%s: the GL path needs %d colour attachments and draw buffers; %s has "
                            "%d and %d",
                            s->name, PL_LAYER_TARGETS, gl_context_renderer(ctx),
                            lim->max_color_attachments, lim->max_draw_buffers);
    if (lim->max_tess_gen_level < 1)
        return dr_error_set(err, DR_ERR_UNSUPPORTED,
                            "%s: %s has no tessellation (GL_MAX_TESS_GEN_LEVEL 0)", s->name,
                            gl_context_renderer(ctx));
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

/* The shader permutation of the plan: geometry, camera, pole, environment,
 * normal, effects (docs/model.md §12). The impostor's fragments are the
 * sphere's own (its normal is always the exact one); it tests the pole only
 * for the hemisphere silhouette of the view-axis pole, the one outline that
 * differs from the sphere's for rays from the eye (§3). */
static pl_permutation choose_permutation(const render_plan *plan, const gl_options *gl)
{
    const dr_scene_data *s = plan->scene;
    pl_permutation perm;
    memset(&perm, 0, sizeof perm);
    perm.ortho = s->camera.type == DR_CAMERA_ORTHOGRAPHIC;
    perm.impostor = gl->geometry == GL_GEOMETRY_IMPOSTOR;
    perm.pole_axis = plan->silhouette.pole == DR_POLE_AXIS &&
                     (!perm.impostor || plan->silhouette.mode == DR_SILHOUETTE_HEMISPHERE);
    perm.env_type = (int)s->environment.type; /* PL_ENV's values are the types */
    perm.exact_normal = gl->exact_normal != 0 && !perm.impostor;
    perm.lod_cull = 1;
    perm.effects = s->effects;
    return perm;
}

static dr_status add_gl_metadata(dr_image *r, const gl_options *gl,
                                 const gl_context *ctx, dr_error *err)
{
    char buf[160];
    int impostor = gl->geometry == GL_GEOMETRY_IMPOSTOR;
    snprintf(buf, sizeof buf, "geometry=%s,cull=%s,cascade=%s,normal=%s",
             gl_geometry_name(gl->geometry), gl->no_cull ? "off" : "on",
             gl->no_cascade ? "off" : "on", gl->exact_normal || impostor ? "exact" : "interpolated");
    dr_status st = dr_image_set_attribute(r, "dropref:gl_renderer", gl_context_renderer(ctx), err);
    if (st == DR_OK)
        st = dr_image_set_attribute(r, "dropref:gl_version", gl_context_version(ctx), err);
    if (st == DR_OK)
        st = dr_image_set_attribute(r, "dropref:gl_options", buf, err);
    return st;
}

/* spp = 1: the one pass is the pixel centre and gives every layer. spp > 1:
 * one jittered pass per sample, then the centre pass for the auxiliary
 * layers. GL jitters the whole image at once: each pass uses the model's
 * stratum and the jitter the model gives pixel 0 (docs/model.md §12). */
static dr_status run_samples(const render_plan *plan, unsigned char *kept_mask, pl_frame *frame,
                             pl_pass_output *po, pl_accumulator *acc, gl_stats *stats,
                             uint32_t *passes_out, dr_error *err)
{
    const render_sampler *sampler = &plan->sampler;
    int w = frame->width, h = frame->height;
    int peels = 0;
    double started = base_clock_seconds();
    uint32_t passes = sampler->spp > 1 ? sampler->spp + 1 : 1;
    for (uint32_t k = 0; k < passes; k++) {
        int centre = k == passes - 1;
        double ox = 0.5, oy = 0.5;
        if (!(centre && sampler->spp > 1))
            render_sampler_offset(sampler, 0, k, &ox, &oy);
        pl_frame_set_sample(frame, ox, oy);
        unsigned what = (centre ? PL_PASS_AUX : 0u) | (centre && sampler->spp > 1 ? 0u : PL_PASS_TERMS);
        dr_status st = pl_frame_run_pass(frame, po, stats, what, centre, kept_mask, err);
        if (st != DR_OK) {
            dr_error_prefix(err, "%s", plan->scene->name);
            return st;
        }
        if (po->peels > peels)
            peels = po->peels;
        double c0 = 1e3 * base_clock_seconds();
        if (what & PL_PASS_TERMS)
            pl_composite_pass(po, w, h, frame->shaded_layers, plan->refract_env, acc);
        if (centre)
            pl_aux_layers(po, w, h, &acc->planes);
        stats->composite_ms += 1e3 * base_clock_seconds() - c0;
        if (plan->progress) {
            dr_progress_event pr = {0};
            pr.stage = DR_PROGRESS_PIXELS;
            pr.what = "rendering the passes";
            pr.fraction = (double)(k + 1) / passes;
            pr.last = k + 1 == passes;
            pr.seconds = base_clock_seconds() - started;
            plan->progress(plan->progress_user, &pr);
        }
    }
    double c0 = 1e3 * base_clock_seconds();
    pl_accumulator_finish(acc);
    stats->composite_ms += 1e3 * base_clock_seconds() - c0;
    /* The peels actually drawn (the most in one pass): peeling stops at the
     * first peel that draws nothing. */
    stats->layers = peels;
    stats->shaded_layers = frame->shaded_layers < peels ? frame->shaded_layers : peels;
    *passes_out = passes;
    return DR_OK;
}

dr_status pl_render(const render_plan *plan, const gl_options *gl,
                    const pl_render_options *options, dr_image **out, gl_stats *out_stats,
                    dr_error *err)
{
    const pl_geometry_hook *hook = options ? options->hook : NULL;
    unsigned char *kept_mask = options ? options->kept_mask : NULL;
    const dr_scene_data *s = plan->scene;
    double start = 1e3 * base_clock_seconds();
    *out = NULL;
    dr_status st = check_scene(s, err);
    if (st != DR_OK)
        return st;
    gl_stats stats;
    memset(&stats, 0, sizeof stats);

    gl_context_desc cd = {4, 0, gl->debug};
    gl_context *ctx = NULL;
    if ((st = gl_context_create(&cd, &ctx, err)) != DR_OK) {
        dr_error_prefix(err, "%s: GL path", s->name);
        return st;
    }
    if ((st = check_context(s, ctx, err)) != DR_OK) {
        gl_context_destroy(ctx);
        return st;
    }
    render_env env;
    if ((st = render_env_init(&env, &s->environment, render_memory_left(s), err)) != DR_OK) {
        dr_error_prefix(err, "%s", s->name);
        gl_context_destroy(ctx);
        return st;
    }
    pl_permutation perm = choose_permutation(plan, gl);
    GLint level_cap = gl_context_limits(ctx)->max_tess_gen_level;

    dr_image *r = NULL;
    pl_frame frame;
    memset(&frame, 0, sizeof frame);
    pl_pass_output po;
    memset(&po, 0, sizeof po);
    pl_accumulator acc;
    memset(&acc, 0, sizeof acc);
    uint32_t passes = 0;
    result_planes planes;
    size_t pixels = (size_t)s->camera.width * (size_t)s->camera.height;
    st = pl_frame_create(&frame, plan, &env, &perm, hook, !gl->no_cull, !gl->no_cascade,
                         plan->sampler.spp > 1, level_cap, err);
    if (st != DR_OK) {
        dr_error_prefix(err, "%s", s->name);
        goto done;
    }
    /* Host memory besides the result: the accumulator's double sums and
     * counts and the read-back targets, held to the scene's budget before
     * they are allocated. */
    size_t host_planes = 6 + (plan->sampler.spp > 1 ? 6 + 6 * (size_t)DR_TERM_COUNT : 0) + 1 +
                         pl_pass_output_planes(frame.layers, frame.shaded_layers);
    if ((st = render_result_create(plan, host_planes, &r, &planes, err)) != DR_OK ||
        (st = add_gl_metadata(r, gl, ctx, err)) != DR_OK)
        goto done;
    if (pl_accumulator_init(&acc, &planes, plan->sampler.spp, pixels) != DR_OK ||
        pl_pass_output_alloc(&po, frame.width, frame.height, frame.layers, frame.shaded_layers) !=
            DR_OK) {
        st = dr_error_set(err, DR_ERR_NOMEM, "%s: no memory for a %dx%d image with %d layers",
                          s->name, frame.width, frame.height, frame.layers);
        goto done;
    }
    for (int k = 0; options && k < options->warmup; k++) {
        gl_stats scratch;
        memset(&scratch, 0, sizeof scratch);
        if ((st = pl_frame_run_pass(&frame, &po, &scratch, PL_PASS_TERMS | PL_PASS_AUX, 0, NULL,
                                    err)) != DR_OK)
            goto done;
    }
    stats.setup_ms = 1e3 * base_clock_seconds() - start;
    if ((st = run_samples(plan, kept_mask, &frame, &po, &acc, &stats, &passes, err)) != DR_OK)
        goto done;
    stats.droplets = s->droplet_count;
    stats.level_cap = level_cap;
    stats.geometry = frame.impostor ? GL_GEOMETRY_IMPOSTOR : GL_GEOMETRY_TESSELLATION;
    stats.passes = passes;
    snprintf(stats.renderer, sizeof stats.renderer, "%s", gl_context_renderer(ctx));
    snprintf(stats.version, sizeof stats.version, "%s", gl_context_version(ctx));
done:
    if (frame.scene)
        pl_frame_destroy(&frame);
    pl_pass_output_free(&po);
    pl_accumulator_release(&acc);
    render_env_release(&env);
    gl_context_destroy(ctx);
    stats.total_ms = 1e3 * base_clock_seconds() - start;
    if (st != DR_OK) {
        dr_image_destroy(r);
        return st;
    }
    if (out_stats)
        *out_stats = stats;
    *out = r;
    return DR_OK;
}
