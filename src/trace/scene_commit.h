/* scene_commit.h — an Embree scene's BVH build with its progress
 * (dr_progress.h) reported from the calling thread (never installed). */
#ifndef DROPREF_TRACE_SCENE_COMMIT_H
#define DROPREF_TRACE_SCENE_COMMIT_H

#include <embree3/rtcore.h>

#include "base_progress.h"

/* rtcCommitScene(scene). With a step running in `progress`, the build runs
 * on a helper thread (Embree's workers join it as they would the caller)
 * while this thread passes Embree's estimate of the fraction built to
 * base_progress_update about ten times a second: Embree calls its monitor
 * from any of its build threads, the dr_progress_fn contract promises the
 * caller's. Without a step, or when no thread can be made, a plain commit. */
void dr_trace_commit(RTCScene scene, base_progress *progress);

#endif
