/* scene_commit.c — dr_trace_commit (scene_commit.h). */
#include "scene_commit.h"

#include <errno.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdbool.h>
#include <time.h>

typedef struct commit_job {
    RTCScene scene;
    atomic_llong millionths; /* the most Embree has reported */
    int done;
    pthread_mutex_t lock;
    pthread_cond_t finished;
} commit_job;

/* Called by Embree from any build thread, possibly several at once. */
static bool monitor(void *user, double n)
{
    commit_job *job = user;
    long long now = (long long)(n * 1e6), seen = atomic_load(&job->millionths);
    while (now > seen && !atomic_compare_exchange_weak(&job->millionths, &seen, now)) {
    }
    return true; /* never cancel */
}

static void *run_commit(void *user)
{
    commit_job *job = user;
    rtcCommitScene(job->scene);
    pthread_mutex_lock(&job->lock);
    job->done = 1;
    pthread_cond_signal(&job->finished);
    pthread_mutex_unlock(&job->lock);
    return NULL;
}

static struct timespec in_a_tenth_of_a_second(void)
{
    struct timespec t;
    clock_gettime(CLOCK_REALTIME, &t);
    t.tv_nsec += 100000000L;
    if (t.tv_nsec >= 1000000000L) {
        t.tv_nsec -= 1000000000L;
        t.tv_sec++;
    }
    return t;
}

void dr_trace_commit(RTCScene scene, base_progress *progress)
{
    if (!progress->running) {
        rtcCommitScene(scene);
        return;
    }
    commit_job job;
    job.scene = scene;
    atomic_init(&job.millionths, 0);
    job.done = 0;
    pthread_t helper;
    if (pthread_mutex_init(&job.lock, NULL) != 0) {
        rtcCommitScene(scene);
        return;
    }
    if (pthread_cond_init(&job.finished, NULL) != 0) {
        pthread_mutex_destroy(&job.lock);
        rtcCommitScene(scene);
        return;
    }
    rtcSetSceneProgressMonitorFunction(scene, monitor, &job);
    if (pthread_create(&helper, NULL, run_commit, &job) != 0) {
        run_commit(&job);
    } else {
        pthread_mutex_lock(&job.lock);
        while (!job.done) {
            struct timespec until = in_a_tenth_of_a_second();
            int rc = pthread_cond_timedwait(&job.finished, &job.lock, &until);
            if (rc == ETIMEDOUT && !job.done) {
                pthread_mutex_unlock(&job.lock);
                base_progress_update(progress, 1e-6 * (double)atomic_load(&job.millionths));
                pthread_mutex_lock(&job.lock);
            }
        }
        pthread_mutex_unlock(&job.lock);
        pthread_join(helper, NULL);
    }
    rtcSetSceneProgressMonitorFunction(scene, NULL, NULL);
    pthread_cond_destroy(&job.finished);
    pthread_mutex_destroy(&job.lock);
}
