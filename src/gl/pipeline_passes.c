/* pipeline_passes.c — the passes of method.md §2 on the GPU: opaque pass,
 * culling pass with transform feedback, the draw (tessellated caps or
 * impostor quads) with up to K depth peels and cascade culling between them
 * (peeling stops at the first peel that draws nothing), and the readback of
 * the targets a pass needs.
 * Each pass ends with glFinish so its time is its own. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base_clock.h"
#include "pipeline_internal.h"

static dr_status opaque_pass(pl_frame *f, dr_error *err)
{
    glBindFramebuffer(GL_FRAMEBUFFER, f->opaque_fbo);
    glViewport(0, 0, f->width, f->height);
    glDisable(GL_CULL_FACE);
    glClearDepth(1.0);
    glClear(GL_DEPTH_BUFFER_BIT);
    /* The environment behind everything, then the meshes depth-tested. */
    glDisable(GL_DEPTH_TEST);
    glDepthMask(GL_FALSE);
    glUseProgram(f->prog.background.id);
    pl_set_uniforms(f, &f->prog.background);
    glBindVertexArray(f->empty_vao);
    glDrawArrays(GL_TRIANGLES, 0, 3);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glDepthMask(GL_TRUE);
    if (f->scene->object_count) {
        glUseProgram(f->prog.opaque.id);
        pl_set_uniforms(f, &f->prog.opaque);
        glBindVertexArray(f->mesh_vao);
        for (size_t o = 0; o < f->scene->object_count; o++) {
            pl_set_rgb(&f->prog.opaque, PL_U_ALBEDO, f->scene->objects[o].mesh.albedo);
            glDrawArrays(GL_TRIANGLES, f->mesh_first[o], f->mesh_count[o]);
        }
    }
    glFinish();
    return gl_check("opaque pass", err);
}

/* Runs a culling program (first pass or cascade) from record array `src`
 * into `dst`; returns the kept count in *kept. */
static dr_status cull_pass(pl_frame *f, const pl_program *program, int src, int dst, size_t count,
                           size_t *kept, const char *what, dr_error *err)
{
    glUseProgram(program->id);
    pl_set_uniforms(f, program);
    glEnable(GL_RASTERIZER_DISCARD);
    glBindTransformFeedback(GL_TRANSFORM_FEEDBACK, f->tf_object);
    glBindBufferBase(GL_TRANSFORM_FEEDBACK_BUFFER, 0, f->record_vbo[dst]);
    glBindVertexArray(f->record_vao[src]);
    glBeginQuery(GL_TRANSFORM_FEEDBACK_PRIMITIVES_WRITTEN, f->query);
    glBeginTransformFeedback(GL_POINTS);
    glDrawArrays(GL_POINTS, 0, (GLsizei)count);
    glEndTransformFeedback();
    glEndQuery(GL_TRANSFORM_FEEDBACK_PRIMITIVES_WRITTEN);
    GLuint written = 0;
    glGetQueryObjectuiv(f->query, GL_QUERY_RESULT, &written);
    glBindBufferBase(GL_TRANSFORM_FEEDBACK_BUFFER, 0, 0);
    glBindTransformFeedback(GL_TRANSFORM_FEEDBACK, 0);
    glDisable(GL_RASTERIZER_DISCARD);
    glFinish();
    *kept = written;
    return gl_check(what, err);
}

/* The levels the TCS emits for the droplets of array `src` (the same
 * dr_droplet_lod of pipeline.glsl), captured by transform feedback. */
static dr_status probe_levels(pl_frame *f, int src, size_t count, gl_stats *stats, dr_error *err)
{
    stats->level_min = stats->level_max = 0;
    stats->bound_broken = 0;
    if (count == 0)
        return DR_OK;
    glUseProgram(f->prog.probe.id);
    pl_set_uniforms(f, &f->prog.probe);
    glEnable(GL_RASTERIZER_DISCARD);
    glBindTransformFeedback(GL_TRANSFORM_FEEDBACK, f->tf_object);
    glBindBufferBase(GL_TRANSFORM_FEEDBACK_BUFFER, 0, f->probe_vbo);
    glBindVertexArray(f->record_vao[src]);
    glBeginTransformFeedback(GL_POINTS);
    glDrawArrays(GL_POINTS, 0, (GLsizei)count);
    glEndTransformFeedback();
    glBindBufferBase(GL_TRANSFORM_FEEDBACK_BUFFER, 0, 0);
    glBindTransformFeedback(GL_TRANSFORM_FEEDBACK, 0);
    glDisable(GL_RASTERIZER_DISCARD);
    GLint *v = malloc(count * 2 * sizeof *v);
    if (!v)
        return dr_error_set(err, DR_ERR_NOMEM, "GL path: no memory for the level probe");
    glBindBuffer(GL_ARRAY_BUFFER, f->probe_vbo);
    glGetBufferSubData(GL_ARRAY_BUFFER, 0, (GLsizeiptr)(count * 2 * sizeof *v), v);
    stats->level_min = v[0];
    stats->level_max = v[0];
    for (size_t i = 0; i < count; i++) {
        if (v[2 * i] < stats->level_min)
            stats->level_min = v[2 * i];
        if (v[2 * i] > stats->level_max)
            stats->level_max = v[2 * i];
        if (!v[2 * i + 1])
            stats->bound_broken++;
    }
    free(v);
    return gl_check("tessellation level probe", err);
}

/* Draws peel `layer` (0-based) of the `count` droplets of array `src` and
 * sets *drew to whether any fragment passed (an occlusion query): a peel
 * that draws nothing leaves every later peel empty too. */
static dr_status draw_layer(pl_frame *f, int layer, int src, size_t count, unsigned what,
                            int *drew, dr_error *err)
{
    int b = layer % 2;
    /* The layer's depth starts as the opaque depth: droplet fragments behind
     * an opaque surface fail the depth test. */
    glBindFramebuffer(GL_READ_FRAMEBUFFER, f->opaque_fbo);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, f->layer_fbo[b]);
    glBlitFramebuffer(0, 0, f->width, f->height, 0, 0, f->width, f->height, GL_DEPTH_BUFFER_BIT,
                      GL_NEAREST);
    glBindFramebuffer(GL_FRAMEBUFFER, f->layer_fbo[b]);
    static const GLfloat zero[4] = {0.0f, 0.0f, 0.0f, 0.0f};
    for (int t = 0; t < PL_LAYER_TARGETS; t++)
        glClearBufferfv(GL_COLOR, t, zero);
    /* Layers past the shaded ones, and every peel ≥ 2 of a pass that needs
     * only the auxiliary layers, only count coverage. */
    const pl_program *program = layer == 0 ? &f->prog.draw_first
                                : layer < f->shaded_layers && (what & PL_PASS_TERMS) ? &f->prog.draw_peel
                                                                                   : &f->prog.draw_count;
    glUseProgram(program->id);
    pl_set_uniforms(f, program);
    glActiveTexture(GL_TEXTURE0 + PL_UNIT_LAYER_DEPTH);
    glBindTexture(GL_TEXTURE_2D, layer > 0 ? f->layer_depth[1 - b] : 0);
    glActiveTexture(GL_TEXTURE0);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glDepthMask(GL_TRUE);
    glBeginQuery(GL_ANY_SAMPLES_PASSED, f->occlusion_query);
    if (f->impostor) {
        /* One quad per droplet at the depth of its nearest point, which may
         * lie before the near plane: depth clamping keeps the quad (the
         * fragment shader clips the hits itself, as the oracle). */
        glEnable(GL_DEPTH_CLAMP);
        glBindVertexArray(f->record_vao[src]);
        glDrawArrays(GL_POINTS, 0, (GLsizei)count);
        glDisable(GL_DEPTH_CLAMP);
    } else {
        /* With the view-axis pole the hemisphere folds back beyond the
         * tangent circle: those triangles face away and are not the visible
         * surface (the eye-facing cap never folds). */
        glEnable(GL_CULL_FACE);
        glCullFace(GL_BACK);
        glFrontFace(GL_CCW);
        if (f->hook) {
            f->hook->draw(f->hook->user, f->record_vbo[src], (GLsizei)count);
        } else {
            glBindVertexArray(f->record_vao[src]);
            glPatchParameteri(GL_PATCH_VERTICES, 1);
            glDrawArrays(GL_PATCHES, 0, (GLsizei)count);
        }
        glDisable(GL_CULL_FACE);
    }
    glEndQuery(GL_ANY_SAMPLES_PASSED);
    GLuint any = 0;
    glGetQueryObjectuiv(f->occlusion_query, GL_QUERY_RESULT, &any);
    *drew = any != 0;
    glFinish();
    char where[64];
    snprintf(where, sizeof where, "%s (layer %d)",
             layer == 0 ? "droplet draw pass" : "droplet peel pass", layer + 1);
    return gl_check(where, err);
}

/* Marks the droplets of record array `src` in mask. */
static dr_status mark_kept(pl_frame *f, int src, size_t count, unsigned char *mask, dr_error *err)
{
    memset(mask, 0, f->droplet_count);
    if (count == 0)
        return DR_OK;
    pl_record *r = malloc(count * sizeof *r);
    if (!r)
        return dr_error_set(err, DR_ERR_NOMEM, "GL path: no memory for the kept droplets");
    glBindBuffer(GL_ARRAY_BUFFER, f->record_vbo[src]);
    glGetBufferSubData(GL_ARRAY_BUFFER, 0, (GLsizeiptr)(count * sizeof *r), r);
    for (size_t i = 0; i < count; i++)
        if (r[i].id < f->droplet_count)
            mask[r[i].id] = 1;
    free(r);
    return gl_check("kept droplet readback", err);
}

dr_status pl_frame_run_pass(pl_frame *f, pl_pass_output *out, gl_stats *stats, unsigned what,
                            int want_stats, unsigned char *kept_mask, dr_error *err)
{
    dr_status st;
    double t0 = 1e3 * base_clock_seconds();
    glActiveTexture(GL_TEXTURE0 + PL_UNIT_OPAQUE_DEPTH);
    glBindTexture(GL_TEXTURE_2D, 0);
    glActiveTexture(GL_TEXTURE0);
    if ((st = opaque_pass(f, err)) != DR_OK)
        return st;
    double t1 = 1e3 * base_clock_seconds();
    stats->opaque_ms += t1 - t0;
    glActiveTexture(GL_TEXTURE0 + PL_UNIT_OPAQUE_DEPTH);
    glBindTexture(GL_TEXTURE_2D, f->opaque_depth);
    glActiveTexture(GL_TEXTURE0);

    int src = 0;
    size_t count = f->droplet_count;
    if (f->cull) {
        if ((st = cull_pass(f, &f->prog.cull, 0, 1, count, &count, "culling pass", err)) != DR_OK)
            return st;
        src = 1;
    }
    double t2 = 1e3 * base_clock_seconds();
    stats->cull_ms += t2 - t1;
    if (want_stats) {
        stats->kept_after_cull = count;
        if (!f->impostor && (st = probe_levels(f, src, count, stats, err)) != DR_OK)
            return st;
        if (kept_mask && (st = mark_kept(f, src, count, kept_mask, err)) != DR_OK)
            return st;
    }

    glPixelStorei(GL_PACK_ALIGNMENT, 4);
    out->layers_drawn = 0;
    out->peels = 0;
    int peels = (what & PL_PASS_AUX) ? f->layers : f->shaded_layers;
    for (int k = 0; k < peels && count > 0; k++) {
        if (k > 0 && f->cascade) {
            double c0 = 1e3 * base_clock_seconds();
            glActiveTexture(GL_TEXTURE0 + PL_UNIT_LAYER_DEPTH);
            glBindTexture(GL_TEXTURE_2D, f->layer_depth[(k - 1) % 2]);
            /* The colour targets still hold layer k − 1 (cleared only when
             * layer k is drawn). */
            glActiveTexture(GL_TEXTURE0 + PL_UNIT_LAYER_ID);
            glBindTexture(GL_TEXTURE_2D, f->layer_color[PL_ALPHA_DROPLET_INDEX]);
            glActiveTexture(GL_TEXTURE0);
            int dst = src == 1 ? 2 : 1;
            char what_pass[64];
            snprintf(what_pass, sizeof what_pass, "cascade culling pass (before layer %d)", k + 1);
            if ((st = cull_pass(f, &f->prog.cascade, src, dst, count, &count, what_pass, err)) != DR_OK)
                return st;
            src = dst;
            stats->cascade_ms += 1e3 * base_clock_seconds() - c0;
            if (want_stats)
                stats->kept_after_cascade[k] = count;
            if (count == 0)
                break; /* no droplet can reach this layer or a later one */
        } else if (want_stats) {
            stats->kept_after_cascade[k] = count;
        }
        double d0 = 1e3 * base_clock_seconds();
        glActiveTexture(GL_TEXTURE0 + PL_UNIT_LAYER_ID);
        glBindTexture(GL_TEXTURE_2D, 0); /* about to be drawn into */
        glActiveTexture(GL_TEXTURE0);
        int drew = 0;
        if ((st = draw_layer(f, k, src, count, what, &drew, err)) != DR_OK)
            return st;
        double d1 = 1e3 * base_clock_seconds();
        stats->draw_ms[k] += d1 - d0;
        stats->draw_total_ms += d1 - d0;
        out->peels = k + 1;
        if (!drew)
            break; /* nothing lies behind this layer's (empty) depth: every later peel is empty */
        out->layers_drawn = k + 1;
        unsigned need = pl_layer_targets(k, f->shaded_layers, what);
        for (int t = 0; t < PL_LAYER_TARGETS; t++)
            if (need & (1u << t))
                pl_read_target(f->layer_fbo[k % 2], t, f->width, f->height, out->layer[k][t]);
        stats->readback_ms += 1e3 * base_clock_seconds() - d1;
    }
    double r0 = 1e3 * base_clock_seconds();
    pl_read_target(f->opaque_fbo, 0, f->width, f->height, out->opaque_color);
    pl_read_target(f->opaque_fbo, 1, f->width, f->height, out->opaque_normal);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    stats->readback_ms += 1e3 * base_clock_seconds() - r0;
    return gl_check("readback", err);
}

