/* render_tiles.c — the rows of the tiles a dr_tile_source hands out.
 *
 * The workers take rows from the tiles in hand (at most TILE_SLOTS, the
 * oldest first), so they go on to the next tile without waiting for the
 * others to finish theirs. The calling thread does everything the source
 * sees: it asks for a tile whenever a slot is free, reports each finished
 * tile, and lets the source poll about every millisecond. A row's pixels
 * depend on nothing but their coordinates, so the tiles, their order and
 * the threads change no bit of the image. */
#include "render_tiles.h"

#include <pthread.h>
#include <string.h>
#include <time.h>

enum { TILE_SLOTS = 2 };

typedef struct tile_slot {
    int used;
    uint64_t order;    /* when it arrived: the oldest is served first */
    uint32_t first, count;
    uint32_t handed;   /* rows given to workers */
    uint32_t finished; /* rows rendered */
} tile_slot;

typedef struct tiles_job {
    render_row_fn row;
    void *user;
    pthread_mutex_t lock;
    pthread_cond_t work;    /* workers: a tile arrived, or the end */
    pthread_cond_t changed; /* calling thread: a tile is finished */
    tile_slot slot[TILE_SLOTS];
    uint64_t arrivals;
    int ended;    /* the source has no more tiles */
    int stopping; /* a failure: workers stop after their row */
} tiles_job;

/* The slot to take a row from: the oldest with rows left; -1 if none. */
static int slot_with_rows(const tiles_job *job)
{
    int best = -1;
    for (int k = 0; k < TILE_SLOTS; k++) {
        const tile_slot *s = &job->slot[k];
        if (s->used && s->handed < s->count && (best < 0 || s->order < job->slot[best].order))
            best = k;
    }
    return best;
}

static void *tiles_worker(void *arg)
{
    tiles_job *job = arg;
    pthread_mutex_lock(&job->lock);
    while (!job->stopping) {
        int k = slot_with_rows(job);
        if (k < 0) {
            if (job->ended)
                break;
            pthread_cond_wait(&job->work, &job->lock);
            continue;
        }
        tile_slot *s = &job->slot[k];
        uint32_t j = s->first + s->handed++;
        pthread_mutex_unlock(&job->lock);
        job->row(job->user, j);
        pthread_mutex_lock(&job->lock);
        if (++s->finished == s->count)
            pthread_cond_signal(&job->changed);
    }
    pthread_mutex_unlock(&job->lock);
    return NULL;
}

static void deadline_in(struct timespec *t, long ns)
{
    clock_gettime(CLOCK_MONOTONIC, t);
    t->tv_nsec += ns;
    if (t->tv_nsec >= 1000000000L) {
        t->tv_sec++;
        t->tv_nsec -= 1000000000L;
    }
}

static int free_slot(const tiles_job *job)
{
    for (int k = 0; k < TILE_SLOTS; k++)
        if (!job->slot[k].used)
            return k;
    return -1;
}

/* The calling thread's loop; called and returns with the lock held. */
static dr_status serve_source(tiles_job *job, const render_plan *plan, uint32_t height,
                              dr_error *err)
{
    const dr_tile_source *src = plan->tiles;
    dr_status st = DR_OK;
    for (;;) {
        /* Report the finished tiles. */
        for (int k = 0; k < TILE_SLOTS && st == DR_OK; k++) {
            tile_slot *s = &job->slot[k];
            if (s->used && s->finished == s->count) {
                uint32_t first = s->first, count = s->count;
                s->used = 0;
                pthread_mutex_unlock(&job->lock);
                if (src->done)
                    st = src->done(src->user, first, count, err);
                pthread_mutex_lock(&job->lock);
            }
        }
        if (st != DR_OK)
            return st;
        int asked_again = 0;
        int k = free_slot(job);
        if (!job->ended && k >= 0) {
            dr_tile_answer answer = DR_TILE_WAIT;
            uint32_t first = 0, count = 0;
            pthread_mutex_unlock(&job->lock);
            st = src->next(src->user, &answer, &first, &count, err);
            if (st == DR_OK && answer == DR_TILE_NEXT &&
                (count == 0 || first >= height || count > height - first))
                st = dr_error_set(err, DR_ERR_INVALID,
                                  "%s: the tile source handed rows [%u, %u + %u), outside the "
                                  "image's rows [0, %u)",
                                  plan->scene->name, first, first, count, height);
            if (st == DR_OK && answer != DR_TILE_NEXT && answer != DR_TILE_END &&
                answer != DR_TILE_WAIT)
                st = dr_error_set(err, DR_ERR_INVALID, "%s: the tile source answered %d",
                                  plan->scene->name, (int)answer);
            pthread_mutex_lock(&job->lock);
            if (st != DR_OK)
                return st;
            if (answer == DR_TILE_NEXT) {
                tile_slot *s = &job->slot[k];
                s->used = 1;
                s->order = job->arrivals++;
                s->first = first;
                s->count = count;
                s->handed = s->finished = 0;
                pthread_cond_broadcast(&job->work);
                asked_again = free_slot(job) >= 0; /* room for one more: ask at once */
            } else if (answer == DR_TILE_END) {
                job->ended = 1;
                pthread_cond_broadcast(&job->work);
            }
        }
        int busy = 0;
        for (int s = 0; s < TILE_SLOTS; s++)
            busy |= job->slot[s].used;
        if (job->ended && !busy)
            return DR_OK;
        if (src->poll) {
            pthread_mutex_unlock(&job->lock);
            st = src->poll(src->user, err);
            pthread_mutex_lock(&job->lock);
            if (st != DR_OK)
                return st;
        }
        if (!asked_again) {
            struct timespec until;
            deadline_in(&until, 1000000L);
            pthread_cond_timedwait(&job->changed, &job->lock, &until);
        }
    }
}

dr_status render_tiles_run(const render_plan *plan, uint32_t height, render_row_fn row,
                           void *user, dr_error *err)
{
    tiles_job job;
    memset(&job, 0, sizeof job);
    job.row = row;
    job.user = user;
    pthread_condattr_t attr;
    pthread_condattr_init(&attr);
    pthread_condattr_setclock(&attr, CLOCK_MONOTONIC);
    pthread_mutex_init(&job.lock, NULL);
    pthread_cond_init(&job.work, NULL);
    pthread_cond_init(&job.changed, &attr);
    pthread_condattr_destroy(&attr);

    pthread_t tid[RENDER_MAX_THREADS];
    int threads = plan->threads < 1 ? 1 : plan->threads;
    if (threads > RENDER_MAX_THREADS)
        threads = RENDER_MAX_THREADS;
    int started = 0;
    for (; started < threads; started++)
        if (pthread_create(&tid[started], NULL, tiles_worker, &job) != 0)
            break;
    dr_status st;
    if (started == 0) {
        st = dr_error_set(err, DR_ERR_BACKEND, "%s: could not start a render thread",
                          plan->scene->name);
    } else {
        pthread_mutex_lock(&job.lock);
        st = serve_source(&job, plan, height, err);
        job.stopping = st != DR_OK;
        job.ended = 1;
        pthread_cond_broadcast(&job.work);
        pthread_mutex_unlock(&job.lock);
        for (int t = 0; t < started; t++)
            pthread_join(tid[t], NULL);
    }
    pthread_cond_destroy(&job.changed);
    pthread_cond_destroy(&job.work);
    pthread_mutex_destroy(&job.lock);
    return st;
}
