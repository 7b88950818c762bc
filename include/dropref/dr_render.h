/* dr_render.h — rendering: a scene in, a layered image out, by one of the
 * backends.
 *
 *  - model (the default): the reference. Every pixel is computed as
 *    docs/model.md defines, in double precision, independently of every
 *    other pixel: the image bits are the same for any thread count.
 *  - gl: the method itself on OpenGL 4, headless (src/gl, docs/model.md
 *    §12), in float: the paper's tessellated caps or ray-cast impostors.
 *  - physical: what physics says — droplets as exact dielectric spheres,
 *    path traced with exact sun connections (dr_physical.h, docs/model.md
 *    §13); its channels are beauty, variance, the path classes and the
 *    auxiliary layers, not the model's terms.
 *
 * Every backend goes through one set-up: the spp and seed, the silhouette
 * and hemisphere pole, the K layers, the channels and the metadata are
 * decided once, the same way for all. The result is a dr_image
 * (dr_image.h) with one float channel per EXR channel (docs/model.md §9,
 * §11): beauty R, G, B, A; variance.R/G/B (spp > 1); <layer>.R/G/B for each
 * radiance layer of the backend (dr_backend_info.layers: the terms of §8 and
 * background, or the path classes of §13); depth.Z; normal.X/Y/Z; id.id;
 * layers.count; and the metadata as string attributes (scene hash, spp,
 * seed, version, backend, effects, silhouette, layers, ...), which
 * dr_image_write_exr writes to the file.
 */
#ifndef DROPREF_DR_RENDER_H
#define DROPREF_DR_RENDER_H

#include <stddef.h>
#include <stdint.h>

#include "dropref/dr_backend.h"
#include "dropref/dr_error.h"
#include "dropref/dr_image.h"
#include "dropref/dr_progress.h"
#include "dropref/dr_scene.h"
#include "dropref/dr_stats.h"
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

/* Tiles: a render spread over processes renders only the tiles a source
 * hands it. A tile is a band of whole rows [first, first + count). A pixel's
 * value depends only on the scene, its coordinates, the sample index and
 * the seed (docs/model.md §11), never on the tile, process or thread that
 * computes it, so the tiles of several processes put together are the
 * single-process image bit for bit. The MPI layer (src/mpi/) is the source
 * `mpirun dropref render` uses; docs/scale.md describes it. Only the
 * backends that render rows on the CPU take a source (DR_BACKEND_CAP_ROWS:
 * the model and the physical backend); the others refuse one with
 * DR_ERR_UNSUPPORTED.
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

/* Zero fields mean "the scene's value" or the default named
 * (dr_render_desc_resolve says what each becomes). */
typedef struct dr_render_desc {
    const dr_scene *scene;         /* required; must outlive the call */
    /* A registered backend (dr_backend.h): "model" (NULL or "", the
     * reference), "gl", "physical". */
    const char *backend;
    /* The backend's options, "key=value" pairs separated by commas
     * (dr_backend.h; `dropref backends` lists them); NULL: its defaults. */
    const char *options;
    int threads;                   /* backends with DR_BACKEND_CAP_ROWS: 0 = every
                                      core this process may run on (its CPU
                                      affinity), at most 256; the others render
                                      on the GPU and ignore it */
    uint32_t spp;                  /* 0: the scene's */
    int override_seed;             /* nonzero: use `seed` below */
    uint64_t seed;
    /* SCENE: the scene's, drawn by a backend that draws only the other
     * outline as that one (with the eye pole the two coincide for rays from
     * the eye, docs/model.md §3). An explicit outline the backend does not
     * draw is refused with DR_ERR_UNSUPPORTED (the GL tessellation draws
     * hemispheres, physics exact spheres). */
    dr_render_silhouette silhouette;
    /* The entry solve of refracted light (docs/model.md §6): 0 = exact
     * (Newton on the residual to convergence, the reference's choice);
     * K in 1..64 = the paper's K Newton steps on the quartic, as a shader
     * with a fixed iteration count runs it. Backends with
     * DR_BACKEND_CAP_ENTRY_SOLVE only; others refuse a nonzero value. */
    int entry_iterations;
    dr_tracer_memory tracer_memory; /* DR_BACKEND_CAP_ROWS; default DR_TRACER_MEMORY_FAST */
    /* Called from the calling thread about ten times a second and once at
     * the end of each stage (dr_progress.h): stage "render" with the
     * fraction of rows done, or "round" per round toward a noise target;
     * may be NULL. */
    dr_progress_fn progress;
    void *progress_user;
    /* NULL: every row, in this process. Else only the tiles it hands out
     * are rendered; the other pixels of the result stay zero. */
    const dr_tile_source *tiles;
    /* NULL, or filled with what the render cost and did (dr_stats.h; the
     * keys are listed in docs/stats.md): the common "render.*" entries and
     * the backend's own. */
    dr_stats *stats;
} dr_render_desc;

enum { DR_RENDER_OPTIONS_SIZE = 1024, DR_RENDER_DESCRIPTION_SIZE = 2048 };

/* Every decision of a render, made the one way dr_render makes it. */
typedef struct dr_render_resolved {
    const dr_backend_info *backend;
    uint32_t spp;
    uint64_t seed;
    dr_render_silhouette silhouette; /* EXACT or HEMISPHERE: what is drawn */
    int hemisphere_pole_axis;        /* 1: −view axis; 0: toward the eye (§3) */
    uint32_t layers;                 /* K */
    int threads;                     /* worker threads (1 for a GPU backend) */
    int entry_iterations;            /* DR_ENTRY_EXACT or K */
    dr_tracer_memory tracer_memory;
    /* Every option of the backend with its value, in the order of its
     * table: "key=value,..." (a flag 0/1, a choice its word). */
    char options[DR_RENDER_OPTIONS_SIZE];
    /* Everything that decides a pixel's bits, "key=value" joined by ';':
     * scene hash, frame, size, backend, options, spp, seed, silhouette,
     * pole, layers, entry solve. Threads and tracer memory are not in it:
     * they change no bit. */
    char description[DR_RENDER_DESCRIPTION_SIZE];
    uint64_t hash; /* FNV-1a 64 of description */
} dr_render_resolved;

/* Resolves desc as dr_render would, without rendering: the defaults of the
 * zero fields, the backend's options, what it can draw. Fails as dr_render
 * fails before it renders (DR_ERR_INVALID, DR_ERR_UNSUPPORTED). */
dr_status dr_render_desc_resolve(const dr_render_desc *desc, dr_render_resolved *out,
                                 dr_error *err);

/* Renders the scene with desc->backend. Fails with DR_ERR_INVALID (a bad
 * desc, naming the field or option), DR_ERR_UNSUPPORTED (what the backend
 * cannot do or the machine lacks, e.g. no GL 4 context), DR_ERR_NOMEM,
 * DR_ERR_BACKEND (Embree or GL failed, naming the pass), DR_ERR_IO (an
 * environment image) or DR_ERR_NONFINITE (a value of the image is not
 * finite: the scene's domain should make that impossible, so it is
 * reported, never written). *out is NULL on failure; destroy it with
 * dr_image_destroy. */
dr_status dr_render(const dr_render_desc *desc, dr_image **out, dr_error *err);

#ifdef __cplusplus
}
#endif
#endif
