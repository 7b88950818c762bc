/* dr_progress.h — what long work tells its caller while it runs: the stage,
 * how far it is, and what it knows of the rest. Loads, BVH builds and
 * renders report through the same callback type, always from the thread
 * that called them, never from a worker.
 */
#ifndef DROPREF_DR_PROGRESS_H
#define DROPREF_DR_PROGRESS_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct dr_progress {
    const char *stage;   /* "render", "round", "load", "bvh", ... */
    /* The fraction of the stage done, in [0, 1]; it never goes back within
     * a stage. For rounds toward a noise target: of the current round. */
    double fraction;
    int done;            /* 1 on the stage's last call */
    double elapsed;      /* seconds since the stage began */
    /* Rounds toward a noise target (stage "round"), else 0: */
    int round;              /* 1, 2, ... */
    uint32_t spp;           /* samples per pixel taken before this round */
    uint32_t round_spp;     /* this round's */
    double noise;           /* relative noise after the last round (0 before the first) */
    double target_noise;
    double last_round_seconds; /* how long the previous round took (0 for the first) */
} dr_progress;

/* Called with `user` and the progress; keep it quick. */
typedef void (*dr_progress_fn)(void *user, const dr_progress *progress);

#ifdef __cplusplus
}
#endif
#endif
