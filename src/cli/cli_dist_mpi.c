/* cli_dist_mpi.c — cli_dist.h in a build with MPI: a render launched by
 * mpirun/mpiexec/srun (or given --mpi) is spread over the ranks by the MPI
 * layer (src/mpi/mpi_tiles.h); anything else stays local, without
 * starting MPI. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli_dist.h"
#include "mpi_tiles.h"

enum { MPI_STATS_MAX_RANKS = 1024 };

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
                          dr_progress_fn progress, void *progress_user, dr_image **out,
                          dr_error *err)
{
    if (d->have_stats)
        mpi_tiles_stats_release(&d->stats);
    d->have_stats = 0;
    /* One rank has no one to share tiles with: the plain render, which also
     * lets `mpirun -np 1` use the GL backend. */
    if (!d->mpi || d->size == 1) {
        dr_render_desc local = *desc;
        local.progress = progress;
        local.progress_user = progress_user;
        return dr_render(&local, out, err);
    }
    mpi_tiles_desc td;
    memset(&td, 0, sizeof td);
    td.comm = d->comm;
    td.tile_rows = tile_rows;
    td.progress = progress;
    td.progress_user = progress_user;
    dr_status st = mpi_tiles_render(&td, desc, out, &d->stats, err);
    d->have_stats = st == DR_OK && d->rank == 0;
    return st;
}

dr_status cli_dist_export_stats(const cli_dist *d, dr_stats *stats, dr_error *err)
{
    if (!d->have_stats)
        return DR_OK;
    const mpi_tiles_stats *s = &d->stats;
    double tiles[MPI_STATS_MAX_RANKS], rows[MPI_STATS_MAX_RANKS], render[MPI_STATS_MAX_RANKS],
        setup[MPI_STATS_MAX_RANKS];
    size_t n = s->per_rank ? (size_t)s->ranks : 0;
    if (n > MPI_STATS_MAX_RANKS)
        n = MPI_STATS_MAX_RANKS; /* the lists keep the first ranks; the totals are whole */
    for (size_t r = 0; r < n; r++) {
        tiles[r] = s->per_rank[r].tiles;
        rows[r] = s->per_rank[r].rows;
        render[r] = s->per_rank[r].render_seconds;
        setup[r] = s->per_rank[r].setup_seconds;
    }
    const struct {
        const char *key;
        double value;
    } numbers[] = {
        {"mpi.ranks", s->ranks},
        {"mpi.tiles", s->tiles},
        {"mpi.tile_rows", s->tile_rows},
        {"mpi.tiles_seconds", s->tiles_seconds},
        {"mpi.gather_seconds", s->gather_seconds},
        {"mpi.gather_bytes", (double)s->gather_bytes},
        /* the render's wall time over the ranks */
        {"mpi.wall_seconds", s->tiles_seconds + s->gather_seconds},
    };
    dr_status st = DR_OK;
    for (size_t i = 0; st == DR_OK && i < sizeof numbers / sizeof numbers[0]; i++)
        st = dr_stats_set_number(stats, numbers[i].key, numbers[i].value, err);
    if (st == DR_OK)
        st = dr_stats_set_numbers(stats, "mpi.rank_tiles", tiles, n, err);
    if (st == DR_OK)
        st = dr_stats_set_numbers(stats, "mpi.rank_rows", rows, n, err);
    if (st == DR_OK)
        st = dr_stats_set_numbers(stats, "mpi.rank_render_seconds", render, n, err);
    if (st == DR_OK)
        st = dr_stats_set_numbers(stats, "mpi.rank_setup_seconds", setup, n, err);
    char hosts[8192];
    size_t used = 0;
    hosts[0] = '\0';
    for (size_t r = 0; r < n && used < sizeof hosts; r++) {
        int w = snprintf(hosts + used, sizeof hosts - used, "%s%s", r ? "," : "",
                         s->per_rank[r].host);
        if (w < 0)
            break;
        used += (size_t)w;
    }
    if (st == DR_OK)
        st = dr_stats_set_text(stats, "mpi.rank_hosts", hosts, err);
    return st;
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
