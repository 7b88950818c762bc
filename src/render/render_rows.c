/* render_rows.c — image rows on worker threads, handed out by an atomic
 * counter; progress from the calling thread. */
#include "render_rows.h"
#include "render_tiles.h"

#include <pthread.h>
#include <stdatomic.h>
#include <time.h>

typedef struct rows_job {
    render_row_fn row;
    void *user;
    uint32_t height;
    atomic_uint next_row;
    atomic_uint rows_done;
} rows_job;

static void *rows_worker(void *arg)
{
    rows_job *job = arg;
    for (;;) {
        uint32_t j = atomic_fetch_add(&job->next_row, 1u);
        if (j >= job->height)
            break;
        job->row(job->user, j);
        atomic_fetch_add(&job->rows_done, 1u);
    }
    return NULL;
}

dr_status render_rows_run(const render_plan *plan, uint32_t height, render_row_fn row,
                          void *user, render_rows_progress progress, void *progress_ctx,
                          dr_error *err)
{
    if (plan->tiles)
        return render_tiles_run(plan, height, row, user, err);
    rows_job job;
    job.row = row;
    job.user = user;
    job.height = height;
    atomic_init(&job.next_row, 0u);
    atomic_init(&job.rows_done, 0u);
    pthread_t tid[RENDER_MAX_THREADS];
    int threads = plan->threads < 1 ? 1 : plan->threads;
    if (threads > RENDER_MAX_THREADS)
        threads = RENDER_MAX_THREADS;
    int started = 0;
    for (; started < threads; started++)
        if (pthread_create(&tid[started], NULL, rows_worker, &job) != 0)
            break;
    if (started == 0)
        return dr_error_set(err, DR_ERR_BACKEND, "%s: could not start a render thread",
                            plan->scene->name);
    /* Fewer threads than asked still give the same image, only slower. */
    while (progress && atomic_load(&job.rows_done) < height) {
        progress(progress_ctx, (double)atomic_load(&job.rows_done) / height);
        struct timespec pause = {0, 100000000L};
        nanosleep(&pause, NULL);
    }
    for (int t = 0; t < started; t++)
        pthread_join(tid[t], NULL);
    if (progress)
        progress(progress_ctx, 1.0);
    return DR_OK;
}
