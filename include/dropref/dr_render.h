/* dr_render.h — rendering: a scene in, a layered image out, by one of the
 * backends.
 *
 *  - model (the default): the reference. Every pixel is computed as
 *    docs/model.md defines, in double precision, independently of every
 *    other pixel: the image bits are the same for any thread count.
 *  - gl: the method itself on OpenGL 4, headless (dr_gl.h, docs/model.md
 *    §12), in float: the paper's tessellated caps or ray-cast impostors.
 *  - physical: what physics says — droplets as exact dielectric spheres,
 *    path traced with exact sun connections (dr_physical.h, docs/model.md
 *    §13); its channels are beauty, variance, the path classes and the
 *    auxiliary layers, not the model's terms.
 *
 * Every backend goes through one set-up: the spp and seed, the silhouette
 * and hemisphere pole, the K layers, the channels and the metadata are
 * decided once, the same way for all. The result holds one float channel
 * per EXR channel (docs/model.md §9, §11): beauty R, G, B, A; variance.R/G/B
 * (spp > 1); <term>.R/G/B for each term of §8 and background (the rows of
 * DR_TERM_TABLE, dr_tables.h); depth.Z; normal.X/Y/Z; id.id; layers.count.
 */
#ifndef DROPREF_DR_RENDER_H
#define DROPREF_DR_RENDER_H

#include <stddef.h>
#include <stdint.h>

#include "dropref/dr_error.h"
#include "dropref/dr_progress.h"
#include "dropref/dr_scene.h"
#include "dropref/dr_tables.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The term layers, DR_TERM_<NAME> for each row of DR_TERM_TABLE. */
typedef enum dr_term {
#define DR_TERM_ROW(NAME, layer) DR_TERM_##NAME,
    DR_TERM_TABLE(DR_TERM_ROW)
#undef DR_TERM_ROW
    DR_TERM_COUNT
} dr_term;

/* The layer name of a term ("front_diffuse", ..., "background"); NULL when
 * out of range. */
const char *dr_term_name(int term);

typedef enum dr_backend {
    DR_BACKEND_MODEL = 0, /* the double-precision reference */
    DR_BACKEND_GL = 1,    /* the paper's OpenGL 4 pipeline (dr_gl.h) */
    DR_BACKEND_PHYSICAL = 2, /* path-traced physics (dr_physical.h) */
    DR_BACKEND_COUNT
} dr_backend;

/* "model", "gl", "physical"; NULL when out of range. */
const char *dr_backend_name(dr_backend backend);

/* The backend called `name`. Fails with DR_ERR_INVALID naming the known
 * backends. */
dr_status dr_backend_from_name(const char *name, dr_backend *out, dr_error *err);

typedef enum dr_render_silhouette {
    DR_RENDER_SILHOUETTE_SCENE = 0, /* what the scene's render block says */
    DR_RENDER_SILHOUETTE_EXACT = 1,
    DR_RENDER_SILHOUETTE_HEMISPHERE = 2
} dr_render_silhouette;

/* How the CPU backends hold the droplets' BVH. No pixel depends on it
 * (bench/trace measures memory and speed of each). */
typedef enum dr_tracer_memory {
    DR_TRACER_MEMORY_FAST = 0,  /* one droplet per Embree primitive: about 90–115
                                   bytes per droplet beside the scene's 32 */
    DR_TRACER_MEMORY_SMALL = 1  /* four neighbours per primitive: about 25 bytes
                                   beside the scene's 32, rays on droplets at
                                   about half the speed */
} dr_tracer_memory;

/* The options only the GL backend has (dr_gl.h). */
typedef struct dr_gl_options dr_gl_options;
/* The options only the physical backend has (dr_physical.h). */
typedef struct dr_physical_options dr_physical_options;

/* Tiles: a render spread over processes renders only the tiles a source
 * hands it. A tile is a band of whole rows [first, first + count). A pixel's
 * value depends only on the scene, its coordinates, the sample index and
 * the seed (docs/model.md §11), never on the tile, process or thread that
 * computes it, so the tiles of several processes put together are the
 * single-process image bit for bit. The MPI layer (src/mpi/) is the source
 * `mpirun dropref render` uses; docs/scale.md describes it. Only the
 * backends that render rows on the CPU take a source (the model); the GL
 * backend refuses one with DR_ERR_UNSUPPORTED.
 *
 * The render asks for a tile whenever it holds fewer than two that its
 * workers have not finished, so the next one is at hand when a worker ends
 * one. Every call comes from the thread that called dr_render, never from a
 * worker, one at a time; a status other than DR_OK (with err filled) stops
 * the render, which fails with it. With a source the render calls no
 * progress callback: the source knows the whole. */
typedef enum dr_tile_answer {
    DR_TILE_END = 0,  /* no more tiles: the render ends when those in hand are done */
    DR_TILE_NEXT = 1, /* render rows [*first, *first + *count) */
    DR_TILE_WAIT = 2  /* none yet: the render asks again about a millisecond later */
} dr_tile_answer;

typedef struct dr_tile_source {
    dr_status (*next)(void *user, dr_tile_answer *answer, uint32_t *first, uint32_t *count,
                      dr_error *err);
    /* Every row of the tile is rendered: its pixels in the result are final.
     * May be NULL. */
    dr_status (*done)(void *user, uint32_t first, uint32_t count, dr_error *err);
    /* Called about every millisecond while the render runs, for the source's
     * own work (rank 0 answers the other ranks here). May be NULL. */
    dr_status (*poll)(void *user, dr_error *err);
    void *user;
} dr_tile_source;

/* Zero fields mean "the scene's value" or the default named. */
typedef struct dr_render_desc {
    const dr_scene *scene;         /* required; must outlive the call */
    dr_backend backend;            /* default: the model */
    int threads;                   /* model: 0 = every core this process may run
                                      on (its CPU affinity), at most 256;
                                      the GL backend renders on the GPU and
                                      ignores it */
    uint32_t spp;                  /* 0: the scene's */
    int override_seed;             /* nonzero: use `seed` below */
    uint64_t seed;
    /* SCENE: the scene's. The GL backend's tessellation draws hemispheres:
     * it takes a scene's "exact" as the hemisphere outline (with the eye
     * pole the two coincide, docs/model.md §3) and refuses an explicit
     * EXACT with DR_ERR_UNSUPPORTED; its impostor (dr_gl.h) draws both.
     * The physical backend draws exact spheres: a scene's "hemisphere" is
     * drawn exact, an explicit HEMISPHERE is refused the same way. */
    dr_render_silhouette silhouette;
    /* The entry solve of refracted light (docs/model.md §6): 0 = exact
     * (Newton on the residual to convergence, the reference's choice);
     * K in 1..64 = the paper's K Newton steps on the quartic, as a shader
     * with a fixed iteration count runs it. Both backends honour it. */
    int entry_iterations;
    dr_tracer_memory tracer_memory; /* CPU backends; default DR_TRACER_MEMORY_FAST */
    /* Called from the calling thread, about ten times a second, with the
     * fraction of rows done; may be NULL. */
    void (*progress)(void *user, double fraction);
    void *progress_user;
    const dr_gl_options *gl;       /* DR_BACKEND_GL: NULL = the defaults */
    const dr_physical_options *physical; /* DR_BACKEND_PHYSICAL: NULL = the defaults */
    /* NULL: every row, in this process. Else only the tiles it hands out
     * are rendered; the other pixels of the result stay zero. */
    const dr_tile_source *tiles;
    /* The steps before the pixels (dr_progress.h): the tracer's BVH builds
     * of the CPU backends. From the calling thread; may be NULL. */
    dr_progress_fn build_progress;
    void *build_progress_user;
} dr_render_desc;

typedef struct dr_render_result dr_render_result;

typedef struct dr_render_stats {
    double seconds;        /* wall time of the pixel loop */
    double build_seconds;  /* Embree BVH build */
    uint64_t rays;         /* rays traced (model: primary rays; physical:
                              every path segment and shadow ray) */
    size_t droplets;
    size_t triangles;
    long long embree_peak_bytes; /* the most Embree held during the render */
    size_t image_bytes;    /* the float channels held by the result */
    int threads;
    uint32_t spp;
} dr_render_stats;

/* Renders the scene with desc->backend. Fails with DR_ERR_INVALID (a bad
 * desc, naming the field), DR_ERR_UNSUPPORTED (what the backend cannot do
 * or the machine lacks, e.g. no GL 4 context), DR_ERR_NOMEM, DR_ERR_BACKEND
 * (Embree or GL failed, naming the pass) or DR_ERR_IO (an environment
 * image). *out is NULL on failure. */
dr_status dr_render(const dr_render_desc *desc, dr_render_result **out, dr_error *err);
void dr_render_result_destroy(dr_render_result *result);

int dr_render_result_width(const dr_render_result *result);
int dr_render_result_height(const dr_render_result *result);
size_t dr_render_result_channel_count(const dr_render_result *result);
const char *dr_render_result_channel_name(const dr_render_result *result, size_t index);
/* width·height floats, row 0 at the top; NULL when there is no such channel. */
const float *dr_render_result_channel(const dr_render_result *result, const char *name);
void dr_render_result_stats(const dr_render_result *result, dr_render_stats *stats);

/* Writes every channel and the metadata (scene hash, spp, seed, version,
 * effects, silhouette, layers; the frame of a time series) to an OpenEXR
 * file, through a temporary file renamed on success. half: store 16-bit
 * half floats. */
dr_status dr_render_write_exr(const dr_render_result *result, const char *path, int half,
                              dr_error *err);

/* A tone-mapped sRGB PNG of the beauty layer (2^exposure scale). */
dr_status dr_render_write_preview(const dr_render_result *result, const char *path,
                                  double exposure, dr_error *err);

#ifdef __cplusplus
}
#endif
#endif
