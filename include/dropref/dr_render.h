/* dr_render.h — the reference renderer: a scene in, a layered image out.
 *
 * Every pixel is computed as docs/model.md defines, in double precision,
 * independently of every other pixel: the image bits are the same for any
 * thread count. The result holds one float channel per EXR channel
 * (docs/model.md §9, §11): beauty R, G, B, A; variance.R/G/B (spp > 1);
 * <term>.R/G/B for each term of §8 and background; depth.Z; normal.X/Y/Z;
 * id.id; layers.count.
 */
#ifndef DROPREF_DR_RENDER_H
#define DROPREF_DR_RENDER_H

#include <stddef.h>
#include <stdint.h>

#include "dropref/dr_error.h"
#include "dropref/dr_scene.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum dr_render_silhouette {
    DR_RENDER_SILHOUETTE_SCENE = 0, /* what the scene's render block says */
    DR_RENDER_SILHOUETTE_EXACT = 1,
    DR_RENDER_SILHOUETTE_HEMISPHERE = 2
} dr_render_silhouette;

/* Zero fields mean "the scene's value" or the default named. */
typedef struct dr_render_desc {
    const dr_scene *scene;         /* required; must outlive the call */
    int threads;                   /* 0: every online core */
    uint32_t spp;                  /* 0: the scene's */
    int override_seed;             /* nonzero: use `seed` below */
    uint64_t seed;
    dr_render_silhouette silhouette;
    /* Called from the calling thread, about ten times a second, with the
     * fraction of rows done; may be NULL. */
    void (*progress)(void *user, double fraction);
    void *progress_user;
} dr_render_desc;

typedef struct dr_render_result dr_render_result;

typedef struct dr_render_stats {
    double seconds;        /* wall time of the pixel loop */
    double build_seconds;  /* Embree BVH build */
    uint64_t rays;         /* primary rays traced */
    size_t droplets;
    size_t triangles;
    long long embree_peak_bytes; /* the most Embree held during the render */
    size_t image_bytes;    /* the float channels held by the result */
    int threads;
    uint32_t spp;
} dr_render_stats;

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
 * effects, silhouette, layers) to an OpenEXR file, through a temporary file
 * renamed on success. half: store 16-bit half floats. */
dr_status dr_render_write_exr(const dr_render_result *result, const char *path, int half,
                              dr_error *err);

/* A tone-mapped sRGB PNG of the beauty layer (2^exposure scale). */
dr_status dr_render_write_preview(const dr_render_result *result, const char *path,
                                  double exposure, dr_error *err);

#ifdef __cplusplus
}
#endif
#endif
