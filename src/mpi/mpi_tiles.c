/* mpi_tiles.c — one render spread over the ranks (mpi_tiles.h).
 *
 * The protocol, all point to point on the caller's communicator:
 *   1. every rank sends rank 0 what it is about to render (mt_key); rank 0
 *      checks them against its own and every rank agrees on the verdict;
 *   2. every rank renders through a dr_tile_source. Rank 0's source takes
 *      tiles from the queue itself and answers the others' ASKs with a
 *      TILE (count 0: no more) from its poll; another rank's source sends
 *      an ASK and picks the answer up on a later call, so the next tile is
 *      on its way while the current one renders, and reports each finished
 *      tile (DONE, for the progress and the per-tile figures);
 *   3. every other rank ends with END (its status, message, tiles and
 *      time); rank 0 answers the ASKs still coming until it has them all;
 *   4. rank 0 sends each a VERDICT: with every rank well and every tile
 *      done, the ranks send their tiles' pixels (PIXELS, in chunks) and rank
 *      0 places them into its result; otherwise nothing is sent, and rank 0
 *      reports the first rank that failed;
 *   5. every rank agrees on the outcome (mpi_agree).
 * Every ASK gets exactly one TILE, so no message is left unmatched, even
 * when a rank fails with an ASK in flight. */
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "mpi_internal.h"
#include "render_result.h"

/* What every rank must agree on to render the same image: the resolved
 * plan (dr_render_desc_resolve: every decision that changes a bit) and the
 * tile rows. */
typedef struct mt_key {
    uint64_t hash;
    uint32_t tile_rows;
    int32_t status; /* this rank's desc is usable */
    char host[64];
    char description[DR_RENDER_DESCRIPTION_SIZE];
    char message[DR_ERROR_MESSAGE_SIZE]; /* why it is not */
} mt_key;

typedef struct mt_end_report {
    int32_t status;
    uint32_t tiles, rows, channels;
    double render_seconds, setup_seconds;
    char host[64];
    char message[DR_ERROR_MESSAGE_SIZE];
} mt_end_report;

typedef struct mt_tile {
    uint32_t first, count;
    int owner; /* the rank it was handed to; -1: not yet */
} mt_tile;

typedef struct mt_ctx {
    MPI_Comm comm;
    int rank, size;
    uint32_t width, height, tile_rows;
    const mpi_tiles_desc *td;
    /* rank 0: the queue, the others' reports, the first failure */
    mt_tile *tiles;
    uint32_t tile_total, next_tile;
    uint64_t rows_done;
    mt_end_report *reports;
    int ended; /* other ranks that sent END */
    int failed_rank;
    double started, last_progress, last_done, own_last_done;
    double first_ask; /* this rank's render asked for its first tile: its set-up is done */
    double *own_seconds;
    uint32_t *own_first, *own_count, own_done;
    /* the other ranks: the ASK in flight, and the tiles received in order */
    MPI_Request ask;
    int asking, end_seen;
    uint32_t reply[2];
    mt_tile *mine;
    uint32_t mine_count, mine_cap;
    uint32_t done_tiles, done_rows;
} mt_ctx;

uint32_t mpi_tiles_default_rows(uint32_t height, int ranks)
{
    uint64_t want = (uint64_t)(ranks < 1 ? 1 : ranks) * 16u;
    uint64_t rows = (height + want - 1) / want;
    return rows < 1 ? 1u : (uint32_t)rows;
}

void mpi_tiles_stats_release(mpi_tiles_stats *s)
{
    if (!s)
        return;
    free(s->per_rank);
    free(s->tile_seconds);
    free(s->tile_first);
    free(s->tile_count);
    memset(s, 0, sizeof *s);
}

static void make_key(const dr_render_desc *d, uint32_t tile_rows, mt_key *k)
{
    memset(k, 0, sizeof *k);
    mpi_host_name(k->host, sizeof k->host);
    k->tile_rows = tile_rows;
    if (!d || !d->scene || d->tiles || d->progress) {
        k->status = DR_ERR_INVALID;
        snprintf(k->message, sizeof k->message,
                 "mpi render: no scene, or a desc with its own tiles or progress");
        return;
    }
    dr_render_resolved res;
    dr_error err;
    if (dr_render_desc_resolve(d, &res, &err) != DR_OK) {
        k->status = (int32_t)err.status;
        snprintf(k->message, sizeof k->message, "%s", err.message);
        return;
    }
    k->hash = res.hash;
    memcpy(k->description, res.description, sizeof k->description);
    k->status = DR_OK;
}

/* Rank 0: the first way rank r's key differs from rank 0's: the first
 * "key=value" of the descriptions that differs, or the tile rows. */
static int key_differs(const mt_key *a, const mt_key *b, char *what, size_t size)
{
    if (a->tile_rows != b->tile_rows)
        return snprintf(what, size, "tile rows %u (rank 0: %u)", b->tile_rows, a->tile_rows) > 0;
    if (a->hash == b->hash && strcmp(a->description, b->description) == 0)
        return 0;
    const char *pa = a->description, *pb = b->description;
    const char *sep = ";";
    while (*pa || *pb) {
        size_t na = strcspn(pa, sep), nb = strcspn(pb, sep);
        /* In the backend's options, the option that differs. */
        if (sep[0] == ';' && strncmp(pa, "options=", 8) == 0 && strncmp(pb, "options=", 8) == 0 &&
            (na != nb || strncmp(pa, pb, na) != 0)) {
            pa += 8;
            pb += 8;
            sep = ",;";
            continue;
        }
        if (na != nb || strncmp(pa, pb, na) != 0)
            return snprintf(what, size, "%s%.*s (rank 0: %.*s)", sep[0] == ',' ? "option " : "",
                            (int)nb, pb, (int)na, pa) > 0;
        pa += na + (pa[na] != '\0');
        pb += nb + (pb[nb] != '\0');
    }
    return snprintf(what, size, "plan hash %016" PRIx64 " (rank 0: %016" PRIx64 ")", b->hash,
                    a->hash) > 0;
}

/* Step 1: the ranks agree that they render the same image. */
static dr_status agree_on_key(MPI_Comm comm, int rank, int size, const mt_key *mine,
                              dr_error *err)
{
    mt_key *all = rank == 0 ? malloc((size_t)size * sizeof *all) : NULL;
    dr_status st = DR_OK;
    if (mine->status != DR_OK)
        st = dr_error_set(err, (dr_status)mine->status, "%s", mine->message);
    if (rank == 0 && !all && st == DR_OK)
        st = dr_error_set(err, DR_ERR_NOMEM, "mpi render: no memory for %d ranks' keys", size);
    /* A rank 0 without memory still takes part: the others gather into
     * nothing it reads. */
    mt_key dummy;
    MPI_Request req;
    MPI_Igather(mine, (int)sizeof *mine, MPI_BYTE, all ? (void *)all : (void *)&dummy,
                (int)sizeof *mine, MPI_BYTE, 0, comm, &req);
    mt_wait(&req, NULL);
    if (rank == 0 && all && st == DR_OK)
        for (int r = 1; r < size && st == DR_OK; r++) {
            char what[256];
            all[r].host[sizeof all[r].host - 1] = '\0';
            if (all[r].status != DR_OK) {
                all[r].message[sizeof all[r].message - 1] = '\0';
                st = dr_error_set(err, (dr_status)all[r].status, "rank %d of %d on %s: %s", r,
                                  size, all[r].host, all[r].message);
            }
            else if ((all[r].description[sizeof all[r].description - 1] = '\0',
                      key_differs(mine, &all[r], what, sizeof what)))
                st = dr_error_set(err, DR_ERR_INVALID,
                                  "rank %d of %d on %s renders another image: %s; every rank "
                                  "must load the same scene with the same options",
                                  r, size, all[r].host, what);
        }
    free(all);
    /* On the other ranks a bad desc is their own failure; a difference
     * found by rank 0 is rank 0's, named there. */
    return mpi_agree(comm, rank == 0 ? st : (mine->status != DR_OK ? st : DR_OK), err);
}

/* ----------------------------------------------------------------- rank 0 */

static void record_failure(mt_ctx *c, int rank)
{
    if (c->failed_rank < 0)
        c->failed_rank = rank;
}

static void report_progress(mt_ctx *c, int force)
{
    if (!c->td->progress)
        return;
    double t = mt_now();
    if (!force && t - c->last_progress < 0.1)
        return;
    c->last_progress = t;
    dr_progress_event p = {0};
    p.stage = DR_PROGRESS_PIXELS;
    p.what = "rendering the tiles over the ranks";
    p.fraction = c->height ? (double)c->rows_done / c->height : 1.0;
    p.last = force;
    p.seconds = t - c->started;
    c->td->progress(c->td->progress_user, &p);
}

/* Answers every message waiting from the other ranks. */
static dr_status serve(mt_ctx *c, dr_error *err)
{
    for (;;) {
        int flag = 0;
        MPI_Status ms;
        MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, c->comm, &flag, &ms);
        if (!flag)
            return DR_OK;
        int from = ms.MPI_SOURCE;
        if (ms.MPI_TAG == MT_TAG_ASK) {
            int32_t ask;
            MPI_Recv(&ask, 1, MPI_INT32_T, from, MT_TAG_ASK, c->comm, MPI_STATUS_IGNORE);
            uint32_t tile[2] = {0, 0};
            if (c->failed_rank < 0 && c->next_tile < c->tile_total) {
                mt_tile *t = &c->tiles[c->next_tile++];
                t->owner = from;
                tile[0] = t->first;
                tile[1] = t->count;
            }
            MPI_Send(tile, 2, MPI_UINT32_T, from, MT_TAG_TILE, c->comm);
        } else if (ms.MPI_TAG == MT_TAG_DONE) {
            uint32_t done[2];
            MPI_Recv(done, 2, MPI_UINT32_T, from, MT_TAG_DONE, c->comm, MPI_STATUS_IGNORE);
            c->rows_done += done[1];
            c->last_done = mt_now();
        } else if (ms.MPI_TAG == MT_TAG_END) {
            mt_end_report *r = &c->reports[from];
            MPI_Recv(r, (int)sizeof *r, MPI_BYTE, from, MT_TAG_END, c->comm, MPI_STATUS_IGNORE);
            r->host[sizeof r->host - 1] = '\0';
            r->message[sizeof r->message - 1] = '\0';
            c->ended++;
            if (r->status != DR_OK)
                record_failure(c, from);
        } else {
            return dr_error_set(err, DR_ERR_BACKEND,
                                "mpi render: rank %d sent a message with tag %d, which the tile "
                                "protocol does not have",
                                from, ms.MPI_TAG);
        }
    }
}

static dr_status root_next(void *user, dr_tile_answer *answer, uint32_t *first, uint32_t *count,
                           dr_error *err)
{
    mt_ctx *c = user;
    if (c->first_ask == 0.0)
        c->first_ask = mt_now();
    dr_status st = serve(c, err);
    if (st != DR_OK)
        return st;
    if (c->failed_rank >= 0 || c->next_tile == c->tile_total) {
        *answer = DR_TILE_END;
        return DR_OK;
    }
    mt_tile *t = &c->tiles[c->next_tile++];
    t->owner = 0;
    *first = t->first;
    *count = t->count;
    *answer = DR_TILE_NEXT;
    return DR_OK;
}

static dr_status root_done(void *user, uint32_t first, uint32_t count, dr_error *err)
{
    (void)err;
    mt_ctx *c = user;
    double t = mt_now();
    double since = c->own_done ? c->own_last_done : c->first_ask;
    if (c->own_seconds && c->own_done < c->tile_total) {
        c->own_seconds[c->own_done] = t - since;
        c->own_first[c->own_done] = first;
        c->own_count[c->own_done] = count;
    }
    c->own_done++;
    c->own_last_done = c->last_done = t;
    c->rows_done += count;
    report_progress(c, 0);
    return DR_OK;
}

static dr_status root_poll(void *user, dr_error *err)
{
    mt_ctx *c = user;
    dr_status st = serve(c, err);
    report_progress(c, 0);
    return st;
}

/* Step 3 on rank 0: serve until every other rank has ended. */
static dr_status drain(mt_ctx *c, dr_error *err)
{
    long sleep_ns = 2000;
    while (c->ended < c->size - 1) {
        int before = c->ended;
        uint64_t rows = c->rows_done;
        dr_status st = serve(c, err);
        if (st != DR_OK)
            return st;
        report_progress(c, 0);
        if (c->ended != before || c->rows_done != rows)
            sleep_ns = 2000;
        struct timespec pause = {0, sleep_ns};
        nanosleep(&pause, NULL);
        if (sleep_ns < 1000000L)
            sleep_ns *= 2;
    }
    return DR_OK;
}

/* Step 4 on rank 0: rank `from`'s tiles (those handed to it, in order),
 * received in chunks into one buffer and placed into the result. */
enum { MT_CHUNK_BYTES = 64 << 20 };

static size_t tiles_rows_of(const mt_ctx *c, int owner)
{
    size_t rows = 0;
    for (uint32_t k = 0; k < c->next_tile; k++)
        if (c->tiles[k].owner == owner)
            rows += c->tiles[k].count;
    return rows;
}

/* Rank 0 receives with MPI's own blocking wait: the gather comes after
 * every rank has rendered, rank 0 is its bottleneck, and a sleeping wait
 * would stretch each protocol step to a scheduler tick. The senders wait
 * sleeping, so a node's idle senders leave its cores to rank 0. */
static void recv_bytes(MPI_Comm comm, int from, unsigned char *buf, size_t bytes)
{
    for (size_t at = 0; at < bytes; at += MT_CHUNK_BYTES) {
        size_t n = bytes - at < MT_CHUNK_BYTES ? bytes - at : MT_CHUNK_BYTES;
        MPI_Recv(buf + at, (int)n, MPI_BYTE, from, MT_TAG_PIXELS, comm, MPI_STATUS_IGNORE);
    }
}

static void send_bytes(MPI_Comm comm, const unsigned char *buf, size_t bytes)
{
    for (size_t at = 0; at < bytes; at += MT_CHUNK_BYTES) {
        size_t n = bytes - at < MT_CHUNK_BYTES ? bytes - at : MT_CHUNK_BYTES;
        MPI_Request req;
        MPI_Isend(buf + at, (int)n, MPI_BYTE, 0, MT_TAG_PIXELS, comm, &req);
        mt_wait(&req, NULL);
    }
}

/* The receive buffer, allocated before rank 0 says "send": once the ranks
 * send, rank 0 must be able to take every byte. */
static dr_status gather_buffer(const mt_ctx *c, size_t channels, float **buf, dr_error *err)
{
    size_t most = 0;
    for (int w = 1; w < c->size; w++) {
        size_t rows = tiles_rows_of(c, w);
        most = rows > most ? rows : most;
    }
    *buf = NULL;
    if (!most)
        return DR_OK;
    if (!(*buf = malloc(most * c->width * channels * sizeof **buf)))
        return dr_error_set(err, DR_ERR_NOMEM,
                            "mpi render: no memory to receive %zu rows of %zu channels", most,
                            channels);
    return DR_OK;
}

static void gather(mt_ctx *c, dr_image *result, float *buf, size_t *bytes_in)
{
    size_t channels = dr_image_channel_count(result);
    size_t row_bytes = (size_t)c->width * sizeof(float);
    *bytes_in = 0;
    for (int w = 1; w < c->size; w++) {
        size_t rows = tiles_rows_of(c, w);
        if (!rows)
            continue;
        size_t bytes = rows * row_bytes * channels;
        recv_bytes(c->comm, w, (unsigned char *)buf, bytes);
        *bytes_in += bytes;
        /* The layout pack_tiles writes: tile by tile, each channel's rows of
         * the tile in turn. */
        const float *at = buf;
        for (uint32_t k = 0; k < c->next_tile; k++) {
            const mt_tile *t = &c->tiles[k];
            if (t->owner != w)
                continue;
            size_t n = (size_t)t->count * c->width;
            for (size_t ch = 0; ch < channels; ch++) {
                float *dst = render_result_channel_data(result, ch);
                memcpy(dst + (size_t)t->first * c->width, at, n * sizeof *at);
                at += n;
            }
        }
    }
}

/* Rank 0's decision after every rank ended: a status and message. */
static dr_status verdict(mt_ctx *c, dr_status own, size_t channels, dr_error *err)
{
    if (own != DR_OK)
        return own; /* rank 0's own message stays */
    if (c->failed_rank > 0) {
        const mt_end_report *r = &c->reports[c->failed_rank];
        return dr_error_set(err, (dr_status)r->status, "rank %d of %d on %s: %s", c->failed_rank,
                            c->size, r->host, r->message);
    }
    for (int w = 1; w < c->size; w++) {
        uint32_t given = 0;
        for (uint32_t k = 0; k < c->next_tile; k++)
            given += c->tiles[k].owner == w;
        const mt_end_report *r = &c->reports[w];
        if (r->tiles != given || r->channels != channels)
            return dr_error_set(err, DR_ERR_BACKEND,
                                "rank %d of %d on %s rendered %u of the %u tiles it was given, "
                                "with %u channels (rank 0: %zu)",
                                w, c->size, r->host, r->tiles, given, r->channels, channels);
    }
    if (c->next_tile != c->tile_total || c->rows_done != c->height)
        return dr_error_set(err, DR_ERR_BACKEND,
                            "mpi render: %" PRIu64 " of %u rows done, %u of %u tiles handed out",
                            c->rows_done, c->height, c->next_tile, c->tile_total);
    return DR_OK;
}

/* ------------------------------------------------------------ other ranks */

static dr_status worker_next(void *user, dr_tile_answer *answer, uint32_t *first,
                             uint32_t *count, dr_error *err)
{
    mt_ctx *c = user;
    if (c->first_ask == 0.0)
        c->first_ask = mt_now();
    if (c->end_seen) {
        *answer = DR_TILE_END;
        return DR_OK;
    }
    if (!c->asking) {
        int32_t ask = 0;
        MPI_Send(&ask, 1, MPI_INT32_T, 0, MT_TAG_ASK, c->comm);
        MPI_Irecv(c->reply, 2, MPI_UINT32_T, 0, MT_TAG_TILE, c->comm, &c->ask);
        c->asking = 1;
    }
    int arrived = 0;
    MPI_Test(&c->ask, &arrived, MPI_STATUS_IGNORE);
    if (!arrived) {
        *answer = DR_TILE_WAIT;
        return DR_OK;
    }
    c->asking = 0;
    if (c->reply[1] == 0) {
        c->end_seen = 1;
        *answer = DR_TILE_END;
        return DR_OK;
    }
    if (c->mine_count == c->mine_cap) {
        uint32_t cap = c->mine_cap ? 2 * c->mine_cap : 64;
        mt_tile *more = realloc(c->mine, cap * sizeof *more);
        if (!more)
            return dr_error_set(err, DR_ERR_NOMEM, "mpi render: no memory for the tile list");
        c->mine = more;
        c->mine_cap = cap;
    }
    c->mine[c->mine_count].first = c->reply[0];
    c->mine[c->mine_count].count = c->reply[1];
    c->mine[c->mine_count].owner = c->rank;
    c->mine_count++;
    *first = c->reply[0];
    *count = c->reply[1];
    *answer = DR_TILE_NEXT;
    return DR_OK;
}

static dr_status worker_done(void *user, uint32_t first, uint32_t count, dr_error *err)
{
    (void)err;
    mt_ctx *c = user;
    uint32_t done[2] = {first, count};
    MPI_Send(done, 2, MPI_UINT32_T, 0, MT_TAG_DONE, c->comm);
    c->done_tiles++;
    c->done_rows += count;
    return DR_OK;
}

/* Step 4 on another rank: its tiles' pixels, in the order they came,
 * packed before END, so that after rank 0's "send" nothing can fail. */
static dr_status pack_tiles(const mt_ctx *c, const dr_image *result, float **buf,
                            size_t *bytes, dr_error *err)
{
    size_t channels = dr_image_channel_count(result);
    size_t rows = 0;
    for (uint32_t k = 0; k < c->mine_count; k++)
        rows += c->mine[k].count;
    *buf = NULL;
    *bytes = rows * c->width * channels * sizeof **buf;
    if (!rows)
        return DR_OK;
    if (!(*buf = malloc(*bytes)))
        return dr_error_set(err, DR_ERR_NOMEM, "mpi render: no memory to send %zu rows", rows);
    float *at = *buf;
    for (uint32_t k = 0; k < c->mine_count; k++) {
        size_t n = (size_t)c->mine[k].count * c->width;
        for (size_t ch = 0; ch < channels; ch++) {
            const float *src =
                dr_image_channel(result, dr_image_channel_name(result, ch));
            memcpy(at, src + (size_t)c->mine[k].first * c->width, n * sizeof *at);
            at += n;
        }
    }
    return DR_OK;
}

/* ------------------------------------------------------------------ all */

static void ctx_free(mt_ctx *c)
{
    free(c->tiles);
    free(c->reports);
    free(c->own_seconds);
    free(c->own_first);
    free(c->own_count);
    free(c->mine);
}

/* Rank 0: the tiles of the queue, top to bottom. */
static dr_status make_queue(mt_ctx *c, dr_error *err)
{
    c->tile_total = (c->height + c->tile_rows - 1) / c->tile_rows;
    c->tiles = calloc(c->tile_total, sizeof *c->tiles);
    c->reports = calloc((size_t)c->size, sizeof *c->reports);
    c->own_seconds = calloc(c->tile_total, sizeof *c->own_seconds);
    c->own_first = calloc(c->tile_total, sizeof *c->own_first);
    c->own_count = calloc(c->tile_total, sizeof *c->own_count);
    if (!c->tiles || !c->reports || !c->own_seconds || !c->own_first || !c->own_count)
        return dr_error_set(err, DR_ERR_NOMEM, "mpi render: no memory for %u tiles",
                            c->tile_total);
    for (uint32_t k = 0; k < c->tile_total; k++) {
        c->tiles[k].first = k * c->tile_rows;
        c->tiles[k].count = c->height - c->tiles[k].first < c->tile_rows
                                ? c->height - c->tiles[k].first
                                : c->tile_rows;
        c->tiles[k].owner = -1;
    }
    return DR_OK;
}

/* An attribute a backend measured over its own rows, measured again over
 * the whole image, so the file is the single-process file. */
static dr_status remeasure(dr_image *result, dr_error *err)
{
    static const char noise_attr[] = "dropref:relative_noise";
    if (!dr_image_attribute(result, noise_attr))
        return DR_OK;
    char value[32];
    snprintf(value, sizeof value, "%.6g", render_result_relative_noise(result));
    return dr_image_set_attribute(result, noise_attr, value, err);
}

static void fill_stats(const mt_ctx *c, double tiles_s, double gather_s, size_t bytes,
                       double own_render_s, mpi_tiles_stats *stats)
{
    stats->ranks = c->size;
    stats->tile_rows = c->tile_rows;
    stats->tiles = c->tile_total;
    stats->tiles_seconds = tiles_s;
    stats->gather_seconds = gather_s;
    stats->gather_bytes = bytes;
    stats->per_rank = calloc((size_t)c->size, sizeof *stats->per_rank);
    if (stats->per_rank) {
        mpi_host_name(stats->per_rank[0].host, sizeof stats->per_rank[0].host);
        stats->per_rank[0].render_seconds = own_render_s;
        stats->per_rank[0].setup_seconds =
            c->first_ask > 0.0 ? c->first_ask - c->started : own_render_s;
        for (uint32_t k = 0; k < c->next_tile; k++)
            if (c->tiles[k].owner >= 0) {
                stats->per_rank[c->tiles[k].owner].tiles++;
                stats->per_rank[c->tiles[k].owner].rows += c->tiles[k].count;
            }
        for (int w = 1; w < c->size; w++) {
            snprintf(stats->per_rank[w].host, sizeof stats->per_rank[w].host, "%s",
                     c->reports[w].host);
            stats->per_rank[w].render_seconds = c->reports[w].render_seconds;
            stats->per_rank[w].setup_seconds = c->reports[w].setup_seconds;
        }
    }
    uint32_t n = c->own_done < c->tile_total ? c->own_done : c->tile_total;
    stats->tile_seconds = malloc((n ? n : 1) * sizeof *stats->tile_seconds);
    stats->tile_first = malloc((n ? n : 1) * sizeof *stats->tile_first);
    stats->tile_count = malloc((n ? n : 1) * sizeof *stats->tile_count);
    if (stats->tile_seconds && stats->tile_first && stats->tile_count) {
        memcpy(stats->tile_seconds, c->own_seconds, n * sizeof *stats->tile_seconds);
        memcpy(stats->tile_first, c->own_first, n * sizeof *stats->tile_first);
        memcpy(stats->tile_count, c->own_count, n * sizeof *stats->tile_count);
        stats->own_tiles = n;
    }
}

dr_status mpi_tiles_render(const mpi_tiles_desc *td, const dr_render_desc *desc,
                           dr_image **out, mpi_tiles_stats *stats, dr_error *err)
{
    *out = NULL;
    if (stats)
        memset(stats, 0, sizeof *stats);
    mt_ctx c;
    memset(&c, 0, sizeof c);
    c.comm = td->comm;
    c.td = td;
    c.failed_rank = -1;
    MPI_Comm_rank(c.comm, &c.rank);
    MPI_Comm_size(c.comm, &c.size);

    /* 1. The same image everywhere. */
    mt_key key;
    uint32_t height = desc && desc->scene ? dr_scene_get(desc->scene)->camera.height : 1;
    c.tile_rows = td->tile_rows ? td->tile_rows : mpi_tiles_default_rows(height, c.size);
    make_key(desc, c.tile_rows, &key);
    dr_status st = agree_on_key(c.comm, c.rank, c.size, &key, err);
    if (st != DR_OK)
        return st;
    const dr_scene_data *sd = dr_scene_get(desc->scene);
    c.width = sd->camera.width;
    c.height = sd->camera.height;
    if (c.rank == 0)
        st = make_queue(&c, err);
    if ((st = mpi_agree(c.comm, st, err)) != DR_OK) {
        ctx_free(&c);
        return st;
    }

    /* 2. The tiles. */
    dr_tile_source src;
    memset(&src, 0, sizeof src);
    src.user = &c;
    if (c.rank == 0) {
        src.next = root_next;
        src.done = root_done;
        src.poll = root_poll;
    } else {
        src.next = worker_next;
        src.done = worker_done;
    }
    dr_render_desc d = *desc;
    d.tiles = &src;
    dr_image *result = NULL;
    c.started = c.last_progress = mt_now();
    st = dr_render(&d, &result, err);
    double render_s = mt_now() - c.started;

    double gather_s = 0.0;
    size_t gathered = 0;
    if (c.rank != 0) {
        /* 3. An ASK in flight always gets its answer; then END. */
        if (c.asking) {
            mt_wait(&c.ask, NULL);
            c.asking = 0;
        }
        float *pixels = NULL;
        size_t bytes = 0;
        mt_end_report r;
        memset(&r, 0, sizeof r);
        r.channels = result ? (uint32_t)dr_image_channel_count(result) : 0;
        if (st == DR_OK)
            st = pack_tiles(&c, result, &pixels, &bytes, err);
        dr_image_destroy(result);
        result = NULL;
        r.status = (int32_t)st;
        r.tiles = c.done_tiles;
        r.rows = c.done_rows;
        r.render_seconds = render_s;
        r.setup_seconds = c.first_ask > 0.0 ? c.first_ask - c.started : render_s;
        mpi_host_name(r.host, sizeof r.host);
        if (st != DR_OK)
            snprintf(r.message, sizeof r.message, "%s", err->message);
        MPI_Request req;
        MPI_Isend(&r, (int)sizeof r, MPI_BYTE, 0, MT_TAG_END, c.comm, &req);
        mt_wait(&req, NULL);
        /* 4. Send the pixels if rank 0 says so. */
        int32_t go = 0;
        MPI_Irecv(&go, 1, MPI_INT32_T, 0, MT_TAG_VERDICT, c.comm, &req);
        mt_wait(&req, NULL);
        if (go && bytes)
            send_bytes(c.comm, (const unsigned char *)pixels, bytes);
        free(pixels);
    } else {
        if (st != DR_OK)
            record_failure(&c, 0);
        dr_status drained = drain(&c, err);
        double tiles_s = mt_now() - (c.first_ask > 0.0 ? c.first_ask : c.started);
        size_t channels = result ? dr_image_channel_count(result) : 0;
        if (st == DR_OK)
            st = drained != DR_OK ? drained : verdict(&c, st, channels, err);
        float *buf = NULL;
        if (st == DR_OK)
            st = gather_buffer(&c, channels, &buf, err);
        int32_t go = st == DR_OK;
        for (int w = 1; w < c.size; w++)
            MPI_Send(&go, 1, MPI_INT32_T, w, MT_TAG_VERDICT, c.comm);
        if (go) {
            double g0 = mt_now();
            gather(&c, result, buf, &gathered);
            gather_s = mt_now() - g0;
            st = remeasure(result, err);
            report_progress(&c, 1);
        }
        free(buf);
        if (stats)
            fill_stats(&c, tiles_s, gather_s, gathered, render_s, stats);
    }
    /* 5. One outcome for all. */
    st = mpi_agree(c.comm, st, err);
    ctx_free(&c);
    if (st != DR_OK) {
        dr_image_destroy(result);
        if (stats)
            mpi_tiles_stats_release(stats);
        return st;
    }
    *out = result;
    return DR_OK;
}
