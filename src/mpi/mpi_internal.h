/* mpi_internal.h — what the files of src/mpi share: the message tags and
 * waits that sleep instead of spinning. */
#ifndef DROPREF_MPI_INTERNAL_H
#define DROPREF_MPI_INTERNAL_H

#include "mpi_tiles.h"

/* The tags of the tile protocol (mpi_tiles.c); the range is this layer's. */
enum {
    MT_TAG_ASK = 7101,     /* rank → 0: a tile, please */
    MT_TAG_TILE = 7102,    /* 0 → rank: uint32 {first, count}; count 0: no more */
    MT_TAG_DONE = 7103,    /* rank → 0: uint32 {first, count} rendered */
    MT_TAG_END = 7104,     /* rank → 0: its render ended (mt_end_report) */
    MT_TAG_VERDICT = 7105, /* 0 → rank: int32 1: send your tiles, 0: stop */
    MT_TAG_PIXELS = 7106,  /* rank → 0: its tiles' pixels, in chunks */
    MT_TAG_AGREE = 7107    /* failing rank → 0: its host and message (mpi_agree) */
};

/* Waits for `req` to complete. OpenMPI's blocking calls spin at full speed;
 * a rank that waits for another would take a core from the ranks still
 * rendering on the same node, so this tests a few times, then polls with
 * growing sleeps (a few microseconds at first, at most a millisecond). */
void mt_wait(MPI_Request *req, MPI_Status *status);

/* Seconds on a monotonic clock. */
double mt_now(void);

#endif
