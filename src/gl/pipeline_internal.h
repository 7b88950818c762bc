/* pipeline_internal.h — what the files of the droplet pipeline share: the
 * programs of one scene's permutation, the GPU resources of one render and
 * the passes (method.md §2). */
#ifndef DROPREF_GL_PIPELINE_INTERNAL_H
#define DROPREF_GL_PIPELINE_INTERNAL_H

#include <epoxy/gl.h>

#include "gl_options.h"
#include "dropref/dr_tables.h"
#include "render_plan.h"
#include "render_result.h"
#include "gl_context.h"
#include "gl_shader.h"
#include "render_env.h"
#include "render_plan.h"
#include "render_result.h"

/* One droplet record of the droplet arrays (input and every culled array):
 * the sphere and its index in the scene's droplet array. */
typedef struct pl_record {
    float sphere[4]; /* centre x, y, z, radius */
    uint32_t id;
} pl_record;

/* The colour targets of a droplet layer (droplet.frag), DR_GL_TARGET_TABLE
 * of dr_tables.h: PL_TARGET_<NAME> holds the term <NAME> (or the normal) in
 * .rgb; PL_ALPHA_<ALPHA> is the target whose .a holds ALPHA. */
enum {
#define PL_TARGET_ROW(NAME, index, ALPHA) PL_TARGET_##NAME = (index),
    DR_GL_TARGET_TABLE(PL_TARGET_ROW)
#undef PL_TARGET_ROW
#define PL_TARGET_ROW(NAME, index, ALPHA) PL_ALPHA_##ALPHA = (index),
    DR_GL_TARGET_TABLE(PL_TARGET_ROW)
#undef PL_TARGET_ROW
#define PL_TARGET_ROW(NAME, index, ALPHA) +1
    PL_LAYER_TARGETS = 0 DR_GL_TARGET_TABLE(PL_TARGET_ROW)
#undef PL_TARGET_ROW
};

/* The targets whose .rgb holds a droplet term: target PL_TARGET_<T> holds
 * DR_TERM_<T>, at the same index (the composite reads them by term). */
#define PL_TERM_TARGET_CHECK(T)                                                                \
    _Static_assert((int)PL_TARGET_##T == (int)DR_TERM_##T, "GL target " #T " must sit at its term index");
PL_TERM_TARGET_CHECK(FRONT_DIFFUSE)
PL_TERM_TARGET_CHECK(FRONT_SPECULAR)
PL_TERM_TARGET_CHECK(BACK_DIFFUSE)
PL_TERM_TARGET_CHECK(BACK_SPECULAR)
PL_TERM_TARGET_CHECK(ENV_REFLECTION)
PL_TERM_TARGET_CHECK(ENV_REFRACTION)
#undef PL_TERM_TARGET_CHECK
enum { PL_TERM_TARGETS = (1u << DR_TERM_BACKGROUND) - 1u };

/* Replaces the tessellated cap by other geometry (the bench's naive
 * instanced-sphere baseline; the impostor is a geometry of its own, not a
 * hook): `vertex_source` is a vertex stage (appended to the core parts —
 * common.glsl, the optics kernels, optics.glsl — and pipeline.glsl) writing
 * pl_offset, pl_sphere and pl_id like
 * droplet.tese; `draw` issues the draw call with the program bound and
 * every uniform set, reading `count` records from `droplets`. */
typedef struct pl_geometry_hook {
    const char *vertex_source;
    void (*draw)(void *user, GLuint droplets, GLsizei count);
    void *user;
} pl_geometry_hook;

/* Every uniform a stage of the pipeline may declare. A program's locations
 * are looked up once, when it is built (pipeline_programs.c names them);
 * one a program does not declare is −1, which glUniform* ignores. */
typedef enum pl_uniform {
    PL_U_VIEW_PROJ, PL_U_VIEWPORT, PL_U_SAMPLE_OFFSET, PL_U_EYE, PL_U_CAM_SIDE, PL_U_CAM_UP,
    PL_U_CAM_FORWARD, PL_U_PROJ_SCALE, PL_U_NEAR, PL_U_FAR,
    PL_U_ENV_COLOR, PL_U_ENV_CUBE, PL_U_ENV_LATLONG, PL_U_SKY_ZENITH, PL_U_SKY_HORIZON,
    PL_U_SKY_GROUND, PL_U_SKY_HAS_SUN, PL_U_SKY_SUN_DIRECTION, PL_U_SKY_SUN_COS,
    PL_U_SKY_SUN_RADIANCE,
    PL_U_LIGHT_DIR, PL_U_LIGHT_RGB, PL_U_N, PL_U_ABSORPTION, PL_U_DIFFUSE, PL_U_ROUGHNESS,
    PL_U_SPECULAR_WEIGHT, PL_U_ENTRY_ITERATIONS, PL_U_LOD_DP, PL_U_LOD_CAP, PL_U_FRUSTUM,
    PL_U_FOOTPRINT_LIMIT, PL_U_OPAQUE_DEPTH, PL_U_LAYER_DEPTH, PL_U_PREV_DEPTH, PL_U_LAYER_ID,
    PL_U_ALBEDO,
    PL_UNIFORM_COUNT
} pl_uniform;

/* A linked program (id 0: not built) and its uniform locations. */
typedef struct pl_program {
    GLuint id;
    GLint loc[PL_UNIFORM_COUNT];
} pl_program;

typedef struct pl_programs {
    pl_program background, opaque;
    pl_program cull, cascade, probe;
    pl_program draw_first, draw_peel, draw_count;
} pl_programs;

/* Which permutation a scene needs (shader #defines). */
typedef struct pl_permutation {
    int ortho, pole_axis, env_type, exact_normal, lod_cull, impostor;
    uint32_t effects;
} pl_permutation;

/* Which of the optional programs a render uses (the others are not built):
 * the first culling pass, the cascade culling pass, the shaded peel
 * (layers ≥ 2 with env_refraction off), the counting peel (layers ≥ 2 with
 * env_refraction on, and every peel ≥ 2 of a pass that only needs the
 * auxiliary layers). */
typedef struct pl_program_needs {
    int cull, cascade, peel, count;
} pl_program_needs;

dr_status pl_programs_build(const pl_permutation *perm, const pl_program_needs *needs,
                            const pl_geometry_hook *hook, pl_programs *out, dr_error *err);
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
/* Sets the uniforms of environment.glsl (dr_environment_lookup) on the
 * bound program. */
void pl_env_uniforms(const pl_program *program, const render_env *env);


/* ------------------------------------------------------------------------ */
/* The GPU state of one render (pipeline_resources.c, pipeline_passes.c)                           */
/* ------------------------------------------------------------------------ */

typedef struct pl_frame {
    const render_plan *plan;
    const dr_scene_data *scene; /* plan->scene */
    const render_env *env;
    const pl_geometry_hook *hook;
    int width, height;
    int layers;        /* K: the most peels a pass draws */
    int shaded_layers; /* 1 with env_refraction on (τ' = 0), else layers */
    int cull, cascade;
    int impostor;      /* the draw pass rasterises impostor quads (PL_IMPOSTOR) */
    GLint level_cap;
    const char *scene_name; /* for messages */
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
    GLuint tf_object, query, occlusion_query;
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
    /* Only the targets a layer needs are allocated and read (pl_layer_targets);
     * the others are NULL. */
    float *layer[DR_GL_MAX_LAYERS][PL_LAYER_TARGETS];
    int layers_drawn;     /* layers 0 .. layers_drawn − 1 hold fragments; later ones are absent */
    int peels;            /* peels drawn (the last may have drawn nothing) */
} pl_pass_output;

/* What a pass is for: the term layers (composited), the auxiliary layers
 * (depth.Z, normal, id, layers.count from the pixel-centre pass), or both. */
enum { PL_PASS_TERMS = 1, PL_PASS_AUX = 2 };

/* The targets (bit t = target t) layer k needs read back for a pass of
 * kind `what`, shaded_layers as in pl_frame (pipeline_readback.c). */
unsigned pl_layer_targets(int k, int shaded_layers, unsigned what);

/* Reads colour attachment `attachment` of fbo (w·h RGBA floats, GL rows). */
void pl_read_target(GLuint fbo, int attachment, int w, int h, float *dst);

/* The programs, uploads and targets of one render (pipeline_resources.c).
 * aux_only_passes: some passes only need the auxiliary layers (spp > 1). */
dr_status pl_frame_create(pl_frame *f, const render_plan *plan, const render_env *env,
                          const pl_permutation *perm, const pl_geometry_hook *hook,
                          int cull, int cascade, int aux_only_passes, GLint level_cap,
                          dr_error *err);
void pl_frame_destroy(pl_frame *f);

/* Sets the camera of one pass: the sample at (ox, oy) inside each pixel
 * (pipeline_uniforms.c). */
void pl_frame_set_sample(pl_frame *f, double ox, double oy);

/* Sets every uniform a stage of the pipeline may declare on the bound
 * program p; those it lacks have location −1 and GL ignores them. */
void pl_set_uniforms(const pl_frame *f, const pl_program *p);
void pl_set_rgb(const pl_program *p, pl_uniform u, dr_rgb v);

/* Runs one pass — opaque, cull, then peels with cascade culling until a
 * peel draws no fragment (or K peels) — and reads the targets `what` needs
 * back into out (buffers owned by out, allocated by the caller through
 * pl_pass_output_alloc). A pass without PL_PASS_AUX peels only the shaded
 * layers. want_stats: fill the culling and level statistics. */
dr_status pl_frame_run_pass(pl_frame *f, pl_pass_output *out, gl_stats *stats, unsigned what,
                            int want_stats, unsigned char *kept_mask, dr_error *err);

/* The float planes (width x height floats each) pl_pass_output_alloc
 * allocates, for the memory budget. */
size_t pl_pass_output_planes(int layers, int shaded_layers);
/* The float planes (of the image's size) pl_pass_output_alloc allocates. */
size_t pl_pass_output_planes(int layers, int shaded_layers);

/* Allocates what pl_frame_run_pass may read for `layers` layers. */
dr_status pl_pass_output_alloc(pl_pass_output *o, int width, int height, int layers,
                               int shaded_layers);
void pl_pass_output_free(pl_pass_output *o);

/* The CPU side of a pass (pipeline_composite.c): the peeled layers of one
 * pass composited front to back through layer_stack_* (docs/model.md §9)
 * into the term targets and the beauty sums, and the auxiliary layers of
 * the pixel-centre pass. */
typedef struct pl_accumulator {
    result_planes planes;
    uint32_t spp;
    size_t pixels;
    double *term_sum;   /* spp > 1: [(q · 3 + c) · pixels + p]; NULL at spp = 1 */
    double *beauty_sum; /* 3 per pixel */
    double *beauty_sq;  /* 3 per pixel; NULL at spp = 1 */
    uint32_t *covered;  /* samples that met a droplet, per pixel */
} pl_accumulator;

dr_status pl_accumulator_init(pl_accumulator *a, const result_planes *planes, uint32_t spp,
                              size_t pixels);
void pl_accumulator_release(pl_accumulator *a);
void pl_composite_pass(const pl_pass_output *o, int width, int height, int shaded_layers,
                       int refract_env, pl_accumulator *a);
void pl_aux_layers(const pl_pass_output *o, int width, int height, const result_planes *pl);
/* Stores every pixel's means (result_finish_pixel) once all passes ran. */
void pl_accumulator_finish(const pl_accumulator *a);

/* The GL backend with an optional geometry hook (NULL: the tessellated
 * hemispheres), `warmup` untimed passes first (so a driver that compiles
 * shaders on first use, as llvmpipe does, is timed warm), and, for the
 * tests, the droplets the first culling pass kept (kept_mask: NULL, or
 * droplet_count bytes set to 1 for each kept in the pixel-centre pass). */
typedef struct pl_render_options {
    const pl_geometry_hook *hook;
    int warmup;
    unsigned char *kept_mask;
} pl_render_options;

/* The options of a plan of the GL backend (its resolved option values). */
gl_options gl_plan_options(const render_plan *plan);

/* Renders the plan; stats (may be NULL) gets the figures of gl_options.h. */
dr_status pl_render(const render_plan *plan, const gl_options *gl,
                    const pl_render_options *options, dr_image **out, gl_stats *stats,
                    dr_error *err);

/* The gl.* statistics (docs/stats.md) of a render's figures. */
dr_status gl_stats_export(const gl_stats *g, dr_stats *stats, dr_error *err);

#endif
