/* pipeline_frame.c — the passes of method.md §2 on the GPU: opaque pass,
 * culling pass with transform feedback, the tessellated draw with up to K
 * depth peels and cascade culling between them (peeling stops at the first
 * peel that draws nothing), and the readback of the targets a pass needs.
 * Each pass ends with glFinish so its time is its own. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "dropref/dr_camera.h"
#include "pipeline_internal.h"

static double now_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return 1e3 * (double)ts.tv_sec + 1e-6 * (double)ts.tv_nsec;
}

static GLuint make_texture(GLenum internal, GLenum format, int w, int h)
{
    GLuint t;
    glGenTextures(1, &t);
    glBindTexture(GL_TEXTURE_2D, t);
    glTexImage2D(GL_TEXTURE_2D, 0, (GLint)internal, w, h, 0, format, GL_FLOAT, NULL);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, 0);
    if (internal == GL_DEPTH_COMPONENT32F)
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_MODE, GL_NONE);
    return t;
}

static dr_status fbo_complete(const pl_frame *f, const char *what, dr_error *err)
{
    GLenum s = glCheckFramebufferStatus(GL_FRAMEBUFFER);
    if (s != GL_FRAMEBUFFER_COMPLETE)
        return dr_error_set(err, DR_ERR_BACKEND,
                            "GL path: the %s framebuffer (%dx%d) is incomplete (0x%04x)", what,
                            f->width, f->height, (unsigned)s);
    return DR_OK;
}

/* The opaque meshes as one unindexed triangle list with each triangle's
 * geometric normal (CCW winding, as the tracer's), drawn per object. */
static dr_status upload_meshes(pl_frame *f, dr_error *err)
{
    const dr_scene_data *s = f->scene;
    size_t total = 0;
    for (size_t o = 0; o < s->object_count; o++)
        total += s->objects[o].mesh.triangle_count;
    f->mesh_first = calloc(s->object_count + 1, sizeof *f->mesh_first);
    f->mesh_count = calloc(s->object_count + 1, sizeof *f->mesh_count);
    float *v = malloc((total ? total : 1) * 18 * sizeof *v);
    if (!f->mesh_first || !f->mesh_count || !v) {
        free(v);
        return dr_error_set(err, DR_ERR_NOMEM, "GL path: no memory for %zu mesh triangles", total);
    }
    size_t k = 0;
    for (size_t o = 0; o < s->object_count; o++) {
        const dr_mesh *m = &s->objects[o].mesh;
        f->mesh_first[o] = (GLint)(k / 6);
        f->mesh_count[o] = (GLsizei)(3 * m->triangle_count);
        for (size_t t = 0; t < m->triangle_count; t++) {
            const float *p[3];
            for (int c = 0; c < 3; c++)
                p[c] = m->positions + 3 * (size_t)m->indices[3 * t + (size_t)c];
            double e1[3], e2[3], n[3];
            for (int c = 0; c < 3; c++) {
                e1[c] = (double)p[1][c] - (double)p[0][c];
                e2[c] = (double)p[2][c] - (double)p[0][c];
            }
            n[0] = e1[1] * e2[2] - e1[2] * e2[1];
            n[1] = e1[2] * e2[0] - e1[0] * e2[2];
            n[2] = e1[0] * e2[1] - e1[1] * e2[0];
            double len = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
            if (len > 0.0)
                for (int c = 0; c < 3; c++)
                    n[c] /= len;
            for (int c = 0; c < 3; c++) {
                for (int a = 0; a < 3; a++)
                    v[k + (size_t)a] = p[c][a];
                for (int a = 0; a < 3; a++)
                    v[k + 3 + (size_t)a] = (float)n[a];
                k += 6;
            }
        }
    }
    glGenVertexArrays(1, &f->mesh_vao);
    glBindVertexArray(f->mesh_vao);
    glGenBuffers(1, &f->mesh_vbo);
    glBindBuffer(GL_ARRAY_BUFFER, f->mesh_vbo);
    glBufferData(GL_ARRAY_BUFFER, (GLsizeiptr)((total ? total : 1) * 18 * sizeof *v), v, GL_STATIC_DRAW);
    free(v);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), (const void *)0);
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), (const void *)(3 * sizeof(float)));
    glEnableVertexAttribArray(0);
    glEnableVertexAttribArray(1);
    glBindVertexArray(0);
    return gl_check("opaque mesh upload", err);
}

static void record_layout(GLuint vao, GLuint vbo)
{
    glBindVertexArray(vao);
    glBindBuffer(GL_ARRAY_BUFFER, vbo);
    glVertexAttribPointer(0, 4, GL_FLOAT, GL_FALSE, sizeof(pl_record), (const void *)0);
    glVertexAttribIPointer(1, 1, GL_UNSIGNED_INT, sizeof(pl_record),
                           (const void *)offsetof(pl_record, id));
    glEnableVertexAttribArray(0);
    glEnableVertexAttribArray(1);
    glBindVertexArray(0);
}

static dr_status upload_droplets(pl_frame *f, dr_error *err)
{
    const dr_scene_data *s = f->scene;
    size_t n = s->droplet_count;
    pl_record *r = malloc(n * sizeof *r);
    if (!r)
        return dr_error_set(err, DR_ERR_NOMEM, "GL path: no memory for %zu droplets", n);
    for (size_t i = 0; i < n; i++) {
        r[i].sphere[0] = (float)s->droplets[i].center.x;
        r[i].sphere[1] = (float)s->droplets[i].center.y;
        r[i].sphere[2] = (float)s->droplets[i].center.z;
        r[i].sphere[3] = (float)s->droplets[i].radius;
        r[i].id = (uint32_t)i;
    }
    f->droplet_count = n;
    glGenBuffers(3, f->record_vbo);
    glGenVertexArrays(3, f->record_vao);
    for (int b = 0; b < 3; b++) {
        glBindBuffer(GL_ARRAY_BUFFER, f->record_vbo[b]);
        glBufferData(GL_ARRAY_BUFFER, (GLsizeiptr)(n * sizeof *r), b == 0 ? r : NULL,
                     b == 0 ? GL_STATIC_DRAW : GL_DYNAMIC_COPY);
        record_layout(f->record_vao[b], f->record_vbo[b]);
    }
    free(r);
    glGenBuffers(1, &f->probe_vbo);
    glBindBuffer(GL_ARRAY_BUFFER, f->probe_vbo);
    glBufferData(GL_ARRAY_BUFFER, (GLsizeiptr)(n * 2 * sizeof(GLint)), NULL, GL_DYNAMIC_READ);
    glGenTransformFeedbacks(1, &f->tf_object);
    glGenQueries(1, &f->query);
    glGenQueries(1, &f->occlusion_query);
    return gl_check("droplet upload", err);
}

static dr_status create_targets(pl_frame *f, dr_error *err)
{
    int w = f->width, h = f->height;
    f->opaque_color = make_texture(GL_RGBA32F, GL_RGBA, w, h);
    f->opaque_normal = make_texture(GL_RGBA32F, GL_RGBA, w, h);
    f->opaque_depth = make_texture(GL_DEPTH_COMPONENT32F, GL_DEPTH_COMPONENT, w, h);
    glGenFramebuffers(1, &f->opaque_fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, f->opaque_fbo);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, f->opaque_color, 0);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT1, GL_TEXTURE_2D, f->opaque_normal, 0);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_TEXTURE_2D, f->opaque_depth, 0);
    static const GLenum two[] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};
    glDrawBuffers(2, two);
    dr_status st = fbo_complete(f, "opaque pass (colour, normal, depth)", err);
    if (st != DR_OK)
        return st;
    for (int t = 0; t < PL_LAYER_TARGETS; t++)
        f->layer_color[t] = make_texture(GL_RGBA32F, GL_RGBA, w, h);
    GLenum bufs[PL_LAYER_TARGETS];
    glGenFramebuffers(2, f->layer_fbo);
    for (int b = 0; b < 2; b++) {
        f->layer_depth[b] = make_texture(GL_DEPTH_COMPONENT32F, GL_DEPTH_COMPONENT, w, h);
        glBindFramebuffer(GL_FRAMEBUFFER, f->layer_fbo[b]);
        for (int t = 0; t < PL_LAYER_TARGETS; t++) {
            bufs[t] = (GLenum)(GL_COLOR_ATTACHMENT0 + t);
            glFramebufferTexture2D(GL_FRAMEBUFFER, bufs[t], GL_TEXTURE_2D, f->layer_color[t], 0);
        }
        glFramebufferTexture2D(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_TEXTURE_2D, f->layer_depth[b], 0);
        glDrawBuffers(PL_LAYER_TARGETS, bufs);
        char what[96];
        snprintf(what, sizeof what, "droplet layer %d of 2 (%d RGBA32F targets, depth)", b + 1,
                 PL_LAYER_TARGETS);
        if ((st = fbo_complete(f, what, err)) != DR_OK)
            return st;
    }
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    return gl_check("render target creation", err);
}

static void set_vec3(const pl_program *p, pl_uniform u, dr_vec3 v)
{
    glUniform3f(p->loc[u], (float)v.x, (float)v.y, (float)v.z);
}

static void set_rgb(const pl_program *p, pl_uniform u, dr_rgb v)
{
    glUniform3f(p->loc[u], (float)v.r, (float)v.g, (float)v.b);
}

/* Every uniform a stage of the pipeline may declare; those the program
 * lacks have location −1 and GL ignores them. Called with the program bound. */
static void set_uniforms(const pl_frame *f, const pl_program *p)
{
    const dr_scene_data *s = f->scene;
    const dr_camera *cam = &s->camera;
    double view[16], proj[16];
    dr_camera_view_matrix(cam, view);
    dr_camera_projection_matrix(cam, proj);
    glUniformMatrix4fv(p->loc[PL_U_VIEW_PROJ], 1, GL_FALSE, f->view_proj);
    glUniform2f(p->loc[PL_U_VIEWPORT], (float)f->width, (float)f->height);
    glUniform2f(p->loc[PL_U_SAMPLE_OFFSET], f->sample_offset[0], f->sample_offset[1]);
    set_vec3(p, PL_U_EYE, cam->position);
    dr_vec3 side = {view[0], view[4], view[8]}, up = {view[1], view[5], view[9]};
    dr_vec3 fwd = dr_camera_forward(cam);
    set_vec3(p, PL_U_CAM_SIDE, side);
    set_vec3(p, PL_U_CAM_UP, up);
    set_vec3(p, PL_U_CAM_FORWARD, fwd);
    glUniform2f(p->loc[PL_U_PROJ_SCALE], (float)proj[0], (float)proj[5]);
    glUniform1f(p->loc[PL_U_NEAR], (float)cam->near_plane);
    glUniform1f(p->loc[PL_U_FAR], (float)cam->far_plane);
    pl_env_uniforms(p, f->env);
    set_vec3(p, PL_U_LIGHT_DIR, s->light.direction);
    set_rgb(p, PL_U_LIGHT_RGB, s->light.intensity);
    glUniform1f(p->loc[PL_U_N], (float)s->liquid.n);
    set_rgb(p, PL_U_ABSORPTION, s->liquid.absorption);
    set_rgb(p, PL_U_DIFFUSE, s->liquid.diffuse);
    glUniform1f(p->loc[PL_U_ROUGHNESS], (float)s->liquid.roughness);
    glUniform1f(p->loc[PL_U_SPECULAR_WEIGHT], (float)s->liquid.specular_weight);
    glUniform1i(p->loc[PL_U_ENTRY_ITERATIONS], -1); /* DR_ENTRY_EXACT */
    glUniform1f(p->loc[PL_U_LOD_DP], (float)s->render.lod_dp);
    glUniform1i(p->loc[PL_U_LOD_CAP], f->level_cap);
    glUniform4fv(p->loc[PL_U_FRUSTUM], 6, f->frustum);
    glUniform1i(p->loc[PL_U_FOOTPRINT_LIMIT], 65536);
    glUniform1i(p->loc[PL_U_OPAQUE_DEPTH], PL_UNIT_OPAQUE_DEPTH);
    glUniform1i(p->loc[PL_U_LAYER_DEPTH], PL_UNIT_LAYER_DEPTH);
    glUniform1i(p->loc[PL_U_PREV_DEPTH], PL_UNIT_LAYER_DEPTH);
    glUniform1i(p->loc[PL_U_LAYER_ID], PL_UNIT_LAYER_ID);
}

void pl_frame_set_sample(pl_frame *f, double ox, double oy)
{
    const dr_camera *cam = &f->scene->camera;
    double view[16], proj[16], m[16];
    dr_camera_view_matrix(cam, view);
    dr_camera_projection_matrix(cam, proj);
    /* Translate NDC so the sample point (i + ox, j + oy) lands on GL's
     * pixel centre: dx = 2(½ − ox)/w, dy = 2(oy − ½)/h (image y is down). */
    double dx = 2.0 * (0.5 - ox) / cam->width, dy = 2.0 * (oy - 0.5) / cam->height;
    for (int c = 0; c < 4; c++) {
        proj[c * 4 + 0] += dx * proj[c * 4 + 3];
        proj[c * 4 + 1] += dy * proj[c * 4 + 3];
    }
    for (int c = 0; c < 4; c++)
        for (int r = 0; r < 4; r++) {
            double sum = 0.0;
            for (int k = 0; k < 4; k++)
                sum += proj[k * 4 + r] * view[c * 4 + k];
            m[c * 4 + r] = sum;
        }
    for (int i = 0; i < 16; i++)
        f->view_proj[i] = (float)m[i];
    /* Frustum planes (Gribb–Hartmann): row3 ± row0, row3 ± row1, row3 ± row2. */
    for (int pl = 0; pl < 6; pl++) {
        int row = pl / 2;
        double sign = (pl % 2) ? -1.0 : 1.0;
        double q[4];
        for (int c = 0; c < 4; c++)
            q[c] = m[c * 4 + 3] + sign * m[c * 4 + row];
        double len = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2]);
        for (int c = 0; c < 4; c++)
            f->frustum[pl * 4 + c] = (float)(q[c] / len);
    }
    f->sample_offset[0] = (float)ox;
    f->sample_offset[1] = (float)oy;
}

dr_status pl_frame_create(pl_frame *f, const dr_scene_data *s, const render_env *env,
                          const pl_permutation *perm, const pl_geometry_hook *hook,
                          int cull, int cascade, int aux_only_passes, GLint level_cap,
                          dr_error *err)
{
    memset(f, 0, sizeof *f);
    f->scene = s;
    f->env = env;
    f->hook = hook;
    f->width = (int)s->camera.width;
    f->height = (int)s->camera.height;
    f->layers = (int)s->render.layers;
    f->shaded_layers = (s->effects & DR_EFFECT_ENV_REFRACTION) ? 1 : f->layers;
    f->cull = cull;
    f->cascade = cascade && f->layers > 1;
    f->level_cap = level_cap;
    f->scene_name = s->name;
    pl_program_needs needs;
    needs.cull = f->cull;
    needs.cascade = f->cascade;
    needs.peel = f->shaded_layers > 1;
    needs.count = f->layers > f->shaded_layers || (f->layers > 1 && aux_only_passes);
    dr_status st;
    if ((st = pl_programs_build(perm, &needs, hook, &f->prog, err)) != DR_OK)
        return st;
    if ((st = pl_env_upload(env, &f->env_gpu, err)) != DR_OK)
        return st;
    glGenVertexArrays(1, &f->empty_vao);
    if ((st = upload_meshes(f, err)) != DR_OK || (st = upload_droplets(f, err)) != DR_OK ||
        (st = create_targets(f, err)) != DR_OK)
        return st;
    pl_frame_set_sample(f, 0.5, 0.5);
    return DR_OK;
}

void pl_frame_destroy(pl_frame *f)
{
    pl_programs_release(&f->prog);
    pl_env_release(&f->env_gpu);
    if (f->empty_vao)
        glDeleteVertexArrays(1, &f->empty_vao);
    if (f->mesh_vao)
        glDeleteVertexArrays(1, &f->mesh_vao);
    if (f->mesh_vbo)
        glDeleteBuffers(1, &f->mesh_vbo);
    glDeleteVertexArrays(3, f->record_vao);
    glDeleteBuffers(3, f->record_vbo);
    if (f->probe_vbo)
        glDeleteBuffers(1, &f->probe_vbo);
    if (f->tf_object)
        glDeleteTransformFeedbacks(1, &f->tf_object);
    if (f->query)
        glDeleteQueries(1, &f->query);
    if (f->occlusion_query)
        glDeleteQueries(1, &f->occlusion_query);
    if (f->opaque_fbo)
        glDeleteFramebuffers(1, &f->opaque_fbo);
    glDeleteFramebuffers(2, f->layer_fbo);
    GLuint tex[] = {f->opaque_color, f->opaque_normal, f->opaque_depth, f->layer_depth[0],
                    f->layer_depth[1]};
    glDeleteTextures(5, tex);
    glDeleteTextures(PL_LAYER_TARGETS, f->layer_color);
    free(f->mesh_first);
    free(f->mesh_count);
    memset(f, 0, sizeof *f);
}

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
    set_uniforms(f, &f->prog.background);
    glBindVertexArray(f->empty_vao);
    glDrawArrays(GL_TRIANGLES, 0, 3);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glDepthMask(GL_TRUE);
    if (f->scene->object_count) {
        glUseProgram(f->prog.opaque.id);
        set_uniforms(f, &f->prog.opaque);
        glBindVertexArray(f->mesh_vao);
        for (size_t o = 0; o < f->scene->object_count; o++) {
            set_rgb(&f->prog.opaque, PL_U_ALBEDO, f->scene->objects[o].mesh.albedo);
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
    set_uniforms(f, program);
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
 * pl_lod_level of pipeline.glsl), captured by transform feedback. */
static dr_status probe_levels(pl_frame *f, int src, size_t count, dr_gl_stats *stats, dr_error *err)
{
    stats->level_min = stats->level_max = 0;
    stats->bound_broken = 0;
    if (count == 0)
        return DR_OK;
    glUseProgram(f->prog.probe.id);
    set_uniforms(f, &f->prog.probe);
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
    set_uniforms(f, program);
    glActiveTexture(GL_TEXTURE0 + PL_UNIT_LAYER_DEPTH);
    glBindTexture(GL_TEXTURE_2D, layer > 0 ? f->layer_depth[1 - b] : 0);
    glActiveTexture(GL_TEXTURE0);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glDepthMask(GL_TRUE);
    /* The eye-facing hemisphere folds back beyond the tangent circle: those
     * triangles face away and are not the visible surface. */
    glEnable(GL_CULL_FACE);
    glCullFace(GL_BACK);
    glFrontFace(GL_CCW);
    glBeginQuery(GL_ANY_SAMPLES_PASSED, f->occlusion_query);
    if (f->hook) {
        f->hook->draw(f->hook->user, f->record_vbo[src], (GLsizei)count);
    } else {
        glBindVertexArray(f->record_vao[src]);
        glPatchParameteri(GL_PATCH_VERTICES, 1);
        glDrawArrays(GL_PATCHES, 0, (GLsizei)count);
    }
    glEndQuery(GL_ANY_SAMPLES_PASSED);
    GLuint any = 0;
    glGetQueryObjectuiv(f->occlusion_query, GL_QUERY_RESULT, &any);
    *drew = any != 0;
    glDisable(GL_CULL_FACE);
    glFinish();
    char where[64];
    snprintf(where, sizeof where, "%s (layer %d)",
             layer == 0 ? "droplet draw pass" : "droplet peel pass", layer + 1);
    return gl_check(where, err);
}

static void read_target(GLuint fbo, int attachment, int w, int h, float *dst)
{
    glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo);
    glReadBuffer((GLenum)(GL_COLOR_ATTACHMENT0 + attachment));
    glReadPixels(0, 0, w, h, GL_RGBA, GL_FLOAT, dst);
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

dr_status pl_frame_run_pass(pl_frame *f, pl_pass_output *out, dr_gl_stats *stats, unsigned what,
                            int want_stats, unsigned char *kept_mask, dr_error *err)
{
    dr_status st;
    double t0 = now_ms();
    glActiveTexture(GL_TEXTURE0 + PL_UNIT_OPAQUE_DEPTH);
    glBindTexture(GL_TEXTURE_2D, 0);
    glActiveTexture(GL_TEXTURE0);
    if ((st = opaque_pass(f, err)) != DR_OK)
        return st;
    double t1 = now_ms();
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
    double t2 = now_ms();
    stats->cull_ms += t2 - t1;
    if (want_stats) {
        stats->kept_after_cull = count;
        if ((st = probe_levels(f, src, count, stats, err)) != DR_OK)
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
            double c0 = now_ms();
            glActiveTexture(GL_TEXTURE0 + PL_UNIT_LAYER_DEPTH);
            glBindTexture(GL_TEXTURE_2D, f->layer_depth[(k - 1) % 2]);
            /* The colour targets still hold layer k − 1 (cleared only when
             * layer k is drawn). */
            glActiveTexture(GL_TEXTURE0 + PL_UNIT_LAYER_ID);
            glBindTexture(GL_TEXTURE_2D, f->layer_color[PL_TARGET_ID]);
            glActiveTexture(GL_TEXTURE0);
            int dst = src == 1 ? 2 : 1;
            char what_pass[64];
            snprintf(what_pass, sizeof what_pass, "cascade culling pass (before layer %d)", k + 1);
            if ((st = cull_pass(f, &f->prog.cascade, src, dst, count, &count, what_pass, err)) != DR_OK)
                return st;
            src = dst;
            stats->cascade_ms += now_ms() - c0;
            if (want_stats)
                stats->kept_after_cascade[k] = count;
            if (count == 0)
                break; /* no droplet can reach this layer or a later one */
        } else if (want_stats) {
            stats->kept_after_cascade[k] = count;
        }
        double d0 = now_ms();
        glActiveTexture(GL_TEXTURE0 + PL_UNIT_LAYER_ID);
        glBindTexture(GL_TEXTURE_2D, 0); /* about to be drawn into */
        glActiveTexture(GL_TEXTURE0);
        int drew = 0;
        if ((st = draw_layer(f, k, src, count, what, &drew, err)) != DR_OK)
            return st;
        double d1 = now_ms();
        stats->draw_ms[k] += d1 - d0;
        stats->draw_total_ms += d1 - d0;
        out->peels = k + 1;
        if (!drew)
            break; /* nothing lies behind this layer's (empty) depth: every later peel is empty */
        out->layers_drawn = k + 1;
        unsigned need = pl_layer_targets(k, f->shaded_layers, what);
        for (int t = 0; t < PL_LAYER_TARGETS; t++)
            if (need & (1u << t))
                read_target(f->layer_fbo[k % 2], t, f->width, f->height, out->layer[k][t]);
        stats->readback_ms += now_ms() - d1;
    }
    double r0 = now_ms();
    read_target(f->opaque_fbo, 0, f->width, f->height, out->opaque_color);
    read_target(f->opaque_fbo, 1, f->width, f->height, out->opaque_normal);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    stats->readback_ms += now_ms() - r0;
    return gl_check("readback", err);
}

unsigned pl_layer_targets(int k, int shaded_layers, unsigned what)
{
    unsigned need = 0;
    if ((what & PL_PASS_TERMS) && k < shaded_layers)
        need |= (1u << (PL_TARGET_COVERAGE + 1)) - 1u; /* the terms and τ: targets 0..5 */
    if (what & PL_PASS_AUX) {
        need |= 1u << PL_TARGET_COVERAGE; /* layers.count */
        if (k == 0)
            need |= 1u << PL_TARGET_DEPTH | 1u << PL_TARGET_ID | 1u << PL_TARGET_NORMAL;
    }
    return need;
}

size_t pl_pass_output_planes(int layers, int shaded_layers)
{
    size_t planes = 8; /* opaque colour and normal, 4 floats each */
    for (int k = 0; k < layers; k++) {
        unsigned need = pl_layer_targets(k, shaded_layers, PL_PASS_TERMS | PL_PASS_AUX);
        for (int t = 0; t < PL_LAYER_TARGETS; t++)
            planes += (need & (1u << t)) ? 4 : 0;
    }
    return planes;
}

dr_status pl_pass_output_alloc(pl_pass_output *o, int width, int height, int layers,
                               int shaded_layers)
{
    memset(o, 0, sizeof *o);
    size_t n = (size_t)width * (size_t)height * 4;
    o->opaque_color = malloc(n * sizeof(float));
    o->opaque_normal = malloc(n * sizeof(float));
    if (!o->opaque_color || !o->opaque_normal)
        return DR_ERR_NOMEM;
    for (int k = 0; k < layers; k++) {
        unsigned need = pl_layer_targets(k, shaded_layers, PL_PASS_TERMS | PL_PASS_AUX);
        for (int t = 0; t < PL_LAYER_TARGETS; t++)
            if ((need & (1u << t)) && !(o->layer[k][t] = malloc(n * sizeof(float))))
                return DR_ERR_NOMEM;
    }
    return DR_OK;
}

void pl_pass_output_free(pl_pass_output *o)
{
    free(o->opaque_color);
    free(o->opaque_normal);
    for (int k = 0; k < DR_GL_MAX_LAYERS; k++)
        for (int t = 0; t < PL_LAYER_TARGETS; t++)
            free(o->layer[k][t]);
    memset(o, 0, sizeof *o);
}
