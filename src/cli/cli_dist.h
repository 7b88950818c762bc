/* cli_dist.h — `dropref render` over several processes (docs/scale.md).
 *
 * In a build with MPI (meson setup -Dmpi=enabled; cli_dist_mpi.c) a render
 * started by an MPI launcher (mpirun, mpiexec, srun: told by the variables
 * it sets) or given --mpi runs on every rank: each loads the scene, the
 * tiles go to whichever rank asks (src/mpi/), rank 0 writes the files and
 * prints. In the default build (cli_dist_local.c) there is no MPI at all:
 * every render is local, and a launch with more than one process is
 * refused, since each would render and write the whole image.
 */
#ifndef DROPREF_CLI_DIST_H
#define DROPREF_CLI_DIST_H

#include <stdint.h>
#include <stdio.h>

#include "dropref/dr_render.h"

typedef struct cli_dist cli_dist;

/* force: --mpi was given. Fails (DR_ERR_UNSUPPORTED, DR_ERR_BACKEND) with a
 * message saying why this process cannot take part. */
dr_status cli_dist_start(int force, cli_dist **out, dr_error *err);

/* Whether the render runs over MPI ranks (possibly only one). */
int cli_dist_active(const cli_dist *d);

/* The processes taking part (1 when local). */
int cli_dist_ranks(const cli_dist *d);

/* Whether this process writes the files and prints (rank 0, or local). */
int cli_dist_is_root(const cli_dist *d);

/* Every rank's status agreed; rank 0's message names the rank that failed
 * (local: mine). */
dr_status cli_dist_agree(cli_dist *d, dr_status mine, dr_error *err);

/* The render: dr_render here, or its tiles over the ranks (tile_rows 0:
 * the default). *out is NULL on every rank but rank 0. */
dr_status cli_dist_render(cli_dist *d, const dr_render_desc *desc, uint32_t tile_rows,
                          dr_progress_fn progress, void *progress_user, dr_image **out,
                          dr_error *err);

/* Rank 0: the last render's figures over the ranks as mpi.* statistics
 * (docs/stats.md; nothing when local). */
dr_status cli_dist_export_stats(const cli_dist *d, dr_stats *stats, dr_error *err);

/* Ends MPI (when it was started) and frees d; NULL is allowed. */
void cli_dist_finish(cli_dist *d);

#endif
