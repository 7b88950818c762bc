/* pipeline_resources.c — the GPU resources of one render: the opaque meshes
 * and the droplet record arrays uploaded, the render targets (opaque pass,
 * two ping-pong peel framebuffers), the programs and the environment. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "pipeline_internal.h"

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

dr_status pl_frame_create(pl_frame *f, const render_plan *plan, const render_env *env,
                          const pl_permutation *perm, const pl_geometry_hook *hook,
                          int cull, int cascade, int aux_only_passes, GLint level_cap,
                          dr_error *err)
{
    const dr_scene_data *s = plan->scene;
    memset(f, 0, sizeof *f);
    f->plan = plan;
    f->scene = s;
    f->env = env;
    f->hook = hook;
    f->width = (int)s->camera.width;
    f->height = (int)s->camera.height;
    f->layers = plan->layers;
    f->shaded_layers = plan->shaded_layers;
    f->cull = cull;
    f->cascade = cascade && f->layers > 1;
    f->impostor = perm->impostor && !hook;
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

