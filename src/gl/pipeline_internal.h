/* pipeline_internal.h — what the files of the droplet pipeline share: the
 * programs of one scene's permutation, the GPU resources of one render and
 * the passes (method.md §2). */
#ifndef DROPREF_GL_PIPELINE_INTERNAL_H
#define DROPREF_GL_PIPELINE_INTERNAL_H

#include <epoxy/gl.h>

#include "dropref/dr_gl.h"
#include "environment.h"
#include "gl_context.h"
#include "gl_shader.h"

/* One droplet record of the droplet arrays (input and every culled array):
 * the sphere and its index in the scene's droplet array. */
typedef struct pl_record {
    float sphere[4]; /* centre x, y, z, radius */
    uint32_t id;
} pl_record;

/* The colour targets of a droplet layer (droplet.frag). */
enum { PL_LAYER_TARGETS = 7, PL_TARGET_NORMAL = 6 };

/* Replaces the tessellated hemisphere by other geometry (the bench's naive
 * baseline): `vertex_source` is a vertex stage (appended to common.glsl,
 * optics.glsl, pipeline.glsl) writing pl_offset, pl_sphere and pl_id like
 * droplet.tese; `draw` issues the draw call with the program bound and
 * every uniform set, reading `count` records from `droplets`. */
typedef struct pl_geometry_hook {
    const char *vertex_source;
    void (*draw)(void *user, GLuint droplets, GLsizei count);
    void *user;
} pl_geometry_hook;

typedef struct pl_programs {
    GLuint background, opaque;
    GLuint cull, cascade, probe;
    GLuint draw_first, draw_peel, draw_count;
} pl_programs;

/* Which permutation a scene needs (shader #defines). */
typedef struct pl_permutation {
    int ortho, pole_axis, env_type, exact_normal, lod_cull;
    uint32_t effects;
} pl_permutation;

dr_status pl_programs_build(const pl_permutation *perm, const pl_geometry_hook *hook,
                            pl_programs *out, dr_error *err);
void pl_programs_release(pl_programs *p);

/* Environment textures (texture units PL_UNIT_CUBE, PL_UNIT_LATLONG). */
enum {
    PL_UNIT_CUBE = 0,
    PL_UNIT_LATLONG = 1,
    PL_UNIT_OPAQUE_DEPTH = 2,
    PL_UNIT_LAYER_DEPTH = 3,
    PL_UNIT_LAYER_ID = 4
};

typedef struct pl_env_gpu {
    GLuint cube, latlong;
} pl_env_gpu;

dr_status pl_env_upload(const render_env *env, pl_env_gpu *out, dr_error *err);
void pl_env_release(pl_env_gpu *g);
/* Sets the env_radiance uniforms of environment.glsl on the bound program. */
void pl_env_uniforms(GLuint program, const render_env *env);


/* ------------------------------------------------------------------------ */
/* The GPU state of one render (pipeline_frame.c)                           */
/* ------------------------------------------------------------------------ */

typedef struct pl_frame {
    const dr_scene_data *scene;
    const render_env *env;
    const pl_geometry_hook *hook;
    int width, height;
    int layers;        /* peels per pass */
    int shaded_layers; /* 1 with env_refraction on (τ' = 0), else layers */
    int cull, cascade;
    GLint level_cap;
    pl_programs prog;
    pl_env_gpu env_gpu;
    GLuint empty_vao;
    /* opaque pass */
    GLuint opaque_fbo, opaque_color, opaque_normal, opaque_depth;
    GLuint mesh_vao, mesh_vbo;
    GLint *mesh_first;
    GLsizei *mesh_count;
    /* droplet arrays: [0] all droplets, [1] and [2] culled (ping-pong) */
    GLuint record_vbo[3], record_vao[3];
    size_t droplet_count;
    GLuint tf_object, query;
    GLuint probe_vbo;
    /* peeled layers: colour targets shared, depth ping-pong */
    GLuint layer_fbo[2], layer_depth[2];
    GLuint layer_color[PL_LAYER_TARGETS];
    /* this pass's camera (single precision for GL) */
    float view_proj[16];
    float frustum[24];
    float sample_offset[2];
} pl_frame;

/* What one pass left on the host. */
typedef struct pl_pass_output {
    float *opaque_color;  /* width·height RGBA, GL row order */
    float *opaque_normal;
    float *layer[DR_GL_MAX_LAYERS][PL_LAYER_TARGETS]; /* NULL: not read */
    int layers_drawn;     /* layers with at least one droplet drawn */
} pl_pass_output;

dr_status pl_frame_create(pl_frame *f, const dr_scene_data *s, const render_env *env,
                          const pl_permutation *perm, const pl_geometry_hook *hook,
                          int cull, int cascade, GLint level_cap, dr_error *err);
void pl_frame_destroy(pl_frame *f);

/* Sets the camera of one pass: the sample at (ox, oy) inside each pixel. */
void pl_frame_set_sample(pl_frame *f, double ox, double oy);

/* Runs one pass — opaque, cull, K peels with cascade culling — and reads
 * every target back into out (buffers owned by out, allocated by the
 * caller through pl_pass_output_alloc). want_stats: fill the culling and
 * level statistics. */
dr_status pl_frame_run_pass(pl_frame *f, pl_pass_output *out, dr_gl_stats *stats,
                            int want_stats, unsigned char *kept_mask, dr_error *err);

dr_status pl_pass_output_alloc(pl_pass_output *o, int width, int height, int layers);
void pl_pass_output_free(pl_pass_output *o);

/* dr_gl_render with an optional geometry hook (NULL: the tessellated
 * hemispheres) and `warmup` untimed passes first (so a driver that compiles
 * shaders on first use, as llvmpipe does, is timed warm). */
typedef struct pl_render_options {
    const pl_geometry_hook *hook;
    int warmup;
} pl_render_options;

dr_status pl_render(const dr_gl_render_desc *desc, const pl_render_options *options,
                    dr_render_result **out, dr_error *err);

#endif
