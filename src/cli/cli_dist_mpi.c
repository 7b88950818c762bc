/* cli_dist_mpi.c — cli_dist.h in a build with MPI: a render launched by
 * mpirun/mpiexec/srun (or given --mpi) is spread over the ranks by the MPI
 * layer (src/mpi/mpi_tiles.h); anything else stays local, without
 * starting MPI. */
#include <stdlib.h>
#include <string.h>

#include "cli_dist.h"
#include "mpi_tiles.h"

struct cli_dist {
    int mpi; /* MPI was started here */
    MPI_Comm comm;
    int rank, size;
    int have_stats;
    mpi_tiles_stats stats;
};

/* Whether an MPI launcher started this process: the variables OpenMPI,
 * PMIx (srun --mpi=pmix), Hydra (MPICH, Intel MPI) and MVAPICH set. */
static int launched(void)
{
    static const char *const vars[] = {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_SIZE",
                                       "PMI_RANK", "MV2_COMM_WORLD_SIZE"};
    for (size_t i = 0; i < sizeof vars / sizeof vars[0]; i++) {
        const char *v = getenv(vars[i]);
        if (v && *v)
            return 1;
    }
    return 0;
}

dr_status cli_dist_start(int force, cli_dist **out, dr_error *err)
{
    *out = calloc(1, sizeof **out);
    if (!*out)
        return dr_error_set(err, DR_ERR_NOMEM, "out of memory");
    cli_dist *d = *out;
    d->size = 1;
    d->comm = MPI_COMM_NULL;
    if (!force && !launched())
        return DR_OK;
    int provided = 0;
    if (MPI_Init_thread(NULL, NULL, MPI_THREAD_FUNNELED, &provided) != MPI_SUCCESS)
        return dr_error_set(err, DR_ERR_BACKEND, "MPI_Init_thread failed");
    d->mpi = 1;
    if (provided < MPI_THREAD_FUNNELED)
        return dr_error_set(err, DR_ERR_UNSUPPORTED,
                            "this MPI does not let a threaded program call it from its main "
                            "thread (MPI_THREAD_FUNNELED)");
    /* A communicator of our own: no other library's messages can match ours. */
    MPI_Comm_dup(MPI_COMM_WORLD, &d->comm);
    MPI_Comm_rank(d->comm, &d->rank);
    MPI_Comm_size(d->comm, &d->size);
    return DR_OK;
}

int cli_dist_active(const cli_dist *d) { return d->mpi; }

int cli_dist_ranks(const cli_dist *d) { return d->size; }

int cli_dist_is_root(const cli_dist *d) { return d->rank == 0; }

dr_status cli_dist_agree(cli_dist *d, dr_status mine, dr_error *err)
{
    return d->mpi ? mpi_agree(d->comm, mine, err) : mine;
}

dr_status cli_dist_render(cli_dist *d, const dr_render_desc *desc, uint32_t tile_rows,
                          void (*progress)(void *user, double fraction),
                          dr_render_result **out, dr_error *err)
{
    if (d->have_stats)
        mpi_tiles_stats_release(&d->stats);
    d->have_stats = 0;
    /* One rank has no one to share tiles with: the plain render, which also
     * lets `mpirun -np 1` use the GL backend. */
    if (!d->mpi || d->size == 1) {
        dr_render_desc local = *desc;
        local.progress = progress;
        return dr_render(&local, out, err);
    }
    mpi_tiles_desc td;
    memset(&td, 0, sizeof td);
    td.comm = d->comm;
    td.tile_rows = tile_rows;
    td.progress = progress;
    dr_status st = mpi_tiles_render(&td, desc, out, &d->stats, err);
    d->have_stats = st == DR_OK && d->rank == 0;
    return st;
}

void cli_dist_print_summary(const cli_dist *d, FILE *out)
{
    if (!d->have_stats)
        return;
    const mpi_tiles_stats *s = &d->stats;
    fprintf(out, "  MPI: %d ranks, %u tiles of %u rows: tiles %.3f s, gather %.3f s (%.1f MiB)\n",
            s->ranks, s->tiles, s->tile_rows, s->tiles_seconds, s->gather_seconds,
            (double)s->gather_bytes / (1 << 20));
    for (int r = 0; s->per_rank && r < s->ranks; r++)
        fprintf(out, "    rank %d on %s: %u tiles, %u rows, render %.3f s (set-up %.3f s)\n", r,
                s->per_rank[r].host, s->per_rank[r].tiles, s->per_rank[r].rows,
                s->per_rank[r].render_seconds, s->per_rank[r].setup_seconds);
}

double cli_dist_wall_seconds(const cli_dist *d)
{
    return d->have_stats ? d->stats.tiles_seconds + d->stats.gather_seconds : -1.0;
}

void cli_dist_finish(cli_dist *d)
{
    if (!d)
        return;
    if (d->have_stats)
        mpi_tiles_stats_release(&d->stats);
    if (d->comm != MPI_COMM_NULL) {
        mpi_barrier(d->comm); /* rank 0 has printed whatever it had to say */
        MPI_Comm_free(&d->comm);
    }
    if (d->mpi)
        MPI_Finalize();
    free(d);
}
