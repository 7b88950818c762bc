/* mpi_tiles.h — one render spread over the ranks of an MPI communicator
 * (docs/scale.md).
 *
 * Every rank has loaded the same scene (replicated: 32 bytes per droplet
 * on every node). Rank 0 runs the work queue: the image is cut into tiles
 * of whole rows, handed out one at a time to whichever rank asks; every
 * rank, rank 0 included, renders the tiles it gets through dr_render's tile
 * source (dr_tile_source) on all its threads, asking for the next tile
 * before it needs it. When every tile is done, rank 0 gathers the other
 * ranks' tiles into its own result: the single-process image bit for bit,
 * because no pixel depends on the tile, rank or thread computing it.
 *
 * Every call here is collective over the communicator and returns the same
 * status on every rank; rank 0's message names the rank that failed
 * ("rank 2 of 3 on node17: ..."). The other ranks' messages are their own.
 * MPI must be initialised with at least MPI_THREAD_FUNNELED: only the thread
 * that calls these makes MPI calls (the render's workers never do). Waits
 * sleep instead of spinning, so a rank waiting for others leaves its cores
 * to the ranks still rendering.
 */
#ifndef DROPREF_MPI_TILES_H
#define DROPREF_MPI_TILES_H

#include <mpi.h>
#include <stddef.h>
#include <stdint.h>

#include "dropref/dr_render.h"

typedef struct mpi_rank_stats {
    char host[64];
    uint32_t tiles, rows;  /* rendered by that rank */
    double render_seconds; /* its dr_render */
    double setup_seconds;  /* of which before its first tile: the BVH build, on every rank */
} mpi_rank_stats;

/* What a render over the ranks cost, filled on rank 0 (zeroed elsewhere).
 * Release with mpi_tiles_stats_release. */
typedef struct mpi_tiles_stats {
    int ranks;
    uint32_t tile_rows, tiles;
    double tiles_seconds;     /* from rank 0's first tile to the last one done anywhere */
    double gather_seconds;    /* receiving the other ranks' tiles and placing them */
    size_t gather_bytes;      /* the pixels received */
    mpi_rank_stats *per_rank; /* ranks entries */
    /* Rank 0's own tiles in the order they were done: each one's time since
     * the previous one was done (or since its first tile was asked for),
     * with all its threads: the measured per-tile cost. */
    double *tile_seconds;
    uint32_t *tile_first, *tile_count;
    uint32_t own_tiles;
} mpi_tiles_stats;

void mpi_tiles_stats_release(mpi_tiles_stats *stats);

/* Rows per tile when none is asked for: about 16 tiles per rank, so ranks
 * that are slower, or given costlier rows, still end together. */
uint32_t mpi_tiles_default_rows(uint32_t height, int ranks);

typedef struct mpi_tiles_desc {
    MPI_Comm comm;
    uint32_t tile_rows; /* 0: mpi_tiles_default_rows */
    /* Rank 0: called from the calling thread about ten times a second with
     * the fraction of rows done on every rank; may be NULL. */
    dr_progress_fn progress;
    void *progress_user;
} mpi_tiles_desc;

/* Renders desc (every rank passes its own, with the same scene and options:
 * a rank whose resolved plan (dr_render_desc_resolve: scene hash, size,
 * spp, seed, backend and its options, silhouette, layers, frame, entry
 * solve) or tile rows differ from rank 0's is an error naming both values;
 * threads and tracer memory may differ, they change no bit).
 * desc->tiles and desc->progress must be NULL: the tiles are this layer's.
 * On rank 0 *out is the whole image; elsewhere NULL. stats may be NULL. A
 * rank that fails (the render, or a value that differs) makes every rank
 * fail, and no image is returned. */
dr_status mpi_tiles_render(const mpi_tiles_desc *td, const dr_render_desc *desc,
                           dr_image **out, mpi_tiles_stats *stats, dr_error *err);

/* Every rank's status agreed: each rank passes its own (and its message in
 * *err when it failed); all return the status of the lowest failing rank,
 * and rank 0's err names that rank. */
dr_status mpi_agree(MPI_Comm comm, dr_status mine, dr_error *err);

/* A barrier that sleeps while it waits. Before MPI_Finalize: a rank that
 * exits with a failure makes mpirun end the job, so rank 0 prints its
 * message first and the others leave only after it. */
void mpi_barrier(MPI_Comm comm);

/* This rank's host name, for messages ("node17"). */
void mpi_host_name(char *out, size_t size);

#endif
