/* dr_progress.h — how far a long step of the library has come: reading a
 * scene's droplet files, hashing the scene, building the tracer's BVHs,
 * rendering the pixels (in one pass, or in rounds toward a noise target).
 *
 * A caller that wants to show progress (the CLI prints a bar on a terminal,
 * one line per step in a log) passes a dr_progress_fn where a desc offers
 * one (dr_scene_load_desc, dr_tracer_desc, dr_render_desc: a render reports
 * its BVH builds and its pixels through the same function). The library
 * prints nothing itself; it calls the function:
 *
 *   - once when a step begins (fraction 0, seconds 0, last 0);
 *   - while it runs, at most about ten times a second, with the fraction
 *     done so far (never decreasing within a step);
 *   - once when it ends (last 1): fraction 1 when the step succeeded, the
 *     fraction reached when it failed (the call that fails then returns the
 *     error as usual).
 *
 * Every step is reported, short or long: a caller that shows only the long
 * ones looks at `seconds`. Calls come one at a time, from the thread that
 * called the library function; the event and its text live for the call
 * only.
 */
#ifndef DROPREF_DR_PROGRESS_H
#define DROPREF_DR_PROGRESS_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef enum dr_progress_stage {
    DR_PROGRESS_DROPLET_FILE = 0, /* a droplet file read and checked (dr_scene_load,
                                     dr_droplets_read) */
    DR_PROGRESS_SCENE_HASH = 1,   /* the loaded scene's hash and bounds (dr_scene_load) */
    DR_PROGRESS_DROPLET_BVH = 2,  /* the droplets checked and their BVH built
                                     (dr_tracer_create) */
    DR_PROGRESS_MESH_BVH = 3,     /* the meshes' BVH built (dr_tracer_create) */
    DR_PROGRESS_PIXELS = 4,       /* a render's pixels, the fraction of rows done (dr_render) */
    DR_PROGRESS_ROUND = 5         /* a round of samples toward a noise target (dr_render of
                                     the physical backend's target_noise): the fraction
                                     of this round; the total is not known beforehand */
} dr_progress_stage;

typedef struct dr_progress_event {
    dr_progress_stage stage;
    const char *what; /* the step in words, e.g. "reading droplets /data/drops.f32" */
    double fraction;  /* of the step done, in [0, 1] */
    double seconds;   /* since the step began */
    int last;         /* 1 on the step's last call */
    /* DR_PROGRESS_ROUND only (else 0): */
    int round;                 /* 1, 2, ...; the step is the rounds together */
    uint32_t spp;              /* samples per pixel taken before this round */
    uint32_t round_spp;        /* this round's */
    double noise;              /* relative noise after the last round (0 before the first) */
    double target_noise;
    double last_round_seconds; /* how long the previous round took (0 for the first) */
} dr_progress_event;

typedef void (*dr_progress_fn)(void *user, const dr_progress_event *event);

#ifdef __cplusplus
}
#endif
#endif
