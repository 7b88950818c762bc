/* gl_options.h — the GL backend's options and the figures of one render
 * (internal: the public face is the registry's option table and the gl.*
 * statistics, dr_backend.h and docs/stats.md).
 *
 * The GL backend draws a scene through EGL (Mesa's surfaceless platform, or
 * an EGL device with the NVIDIA driver) the way method.md §2 describes —
 * opaque pass, culling pass with transform feedback, tessellated visible
 * caps (or ray-cast sphere impostors) shaded per docs/model.md §8, K
 * depth-peeled layers with cascade culling — and returns an image with
 * exactly the model's channels, composited on the CPU by the model's own
 * compositing rule. docs/model.md §12 states what differs from the model
 * (float precision, the tessellated silhouette, the culling artefact). It
 * fails with DR_ERR_UNSUPPORTED (message naming what is missing) when no
 * suitable GL 4 context can be created, with DR_ERR_BACKEND naming the pass
 * on a GL error.
 */
#ifndef DROPREF_GL_OPTIONS_H
#define DROPREF_GL_OPTIONS_H

#include <stddef.h>
#include <stdint.h>

#include "dropref/dr_error.h"
#include "dropref/dr_render.h"
#include "dropref/dr_scene.h"

/* DR_GL_MAX_LAYERS (the most layers the GL path peels) is a limit of
 * dr_tables.h. */

/* What the draw pass rasterises for each droplet (docs/model.md §12). */
typedef enum gl_geometry {
    GL_GEOMETRY_SCENE = 0,        /* the scene's render.gl_geometry */
    GL_GEOMETRY_TESSELLATION = 1, /* the paper's: the tessellated visible cap, the
                                        LOD formula's level */
    GL_GEOMETRY_IMPOSTOR = 2      /* one screen-space quad bounding the sphere's
                                        projection; the fragment shader meets the
                                        view ray with the sphere */
} gl_geometry;

/* "tessellation", "impostor"; NULL for GL_GEOMETRY_SCENE or out of range. */
const char *gl_geometry_name(gl_geometry geometry);

/* Where the time of one render went, and what the culling kept. Times are
 * wall milliseconds summed over the spp passes (glFinish after each pass). */
typedef struct gl_stats {
    double opaque_ms;                   /* opaque pass (background + meshes) */
    double cull_ms;                     /* first culling pass */
    double cascade_ms;                  /* every cascade culling pass */
    double draw_ms[DR_GL_MAX_LAYERS];   /* draw pass of each peeled layer */
    double draw_total_ms;
    double readback_ms;                 /* glReadPixels of every target */
    double composite_ms;                /* the CPU composite (layer_stack_*) */
    double setup_ms;                    /* context, programs, uploads */
    double total_ms;                    /* the whole GL render (dr_render) */
    int layers;                         /* peels drawn per pass (the most in one pass;
                                           ≤ K, fewer when peeling ran out of depth) */
    int shaded_layers;                  /* of which shaded (the rest count only) */
    size_t droplets;                    /* in the scene */
    size_t kept_after_cull;             /* after the first culling pass (centre pass) */
    size_t kept_after_cascade[DR_GL_MAX_LAYERS]; /* [k]: drawn in layer k (centre pass) */
    int level_min, level_max;           /* tessellation levels emitted (centre pass) */
    size_t bound_broken;                /* kept droplets whose level hit the cap */
    int level_cap;                      /* GL_MAX_TESS_GEN_LEVEL */
    gl_geometry geometry;            /* what was drawn (never _SCENE); the level
                                           fields are 0 for the impostor */
    uint32_t passes;                    /* rendering passes (spp, + 1 for the aux layers) */
    char renderer[128];                 /* GL_RENDERER */
    char version[128];                  /* GL_VERSION */
} gl_stats;

/* The GL backend's options, from its option table (gl_backend.c); zero
 * fields are the defaults: culling and cascade culling on, the paper's
 * interpolated normal. */
struct gl_options {
    gl_geometry geometry;   /* never GL_GEOMETRY_SCENE once resolved */
    int no_cull;            /* nonzero: keep every droplet (no culling pass) */
    int no_cascade;         /* nonzero: no cascade culling between layers */
    int exact_normal;       /* nonzero: normal from the view ray ∩ sphere (the
                               impostor's normal is always that one) */
    int debug;              /* nonzero: a KHR_debug context */
};
typedef struct gl_options gl_options;

#endif
