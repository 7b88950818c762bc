/* cli_dist_local.c — cli_dist.h in the default build: no MPI. A process
 * an MPI launcher started as one of several is refused, naming the build
 * option: rendering and writing the whole image N times over is never what
 * was meant. */
#include <stdlib.h>

#include "cli_dist.h"

struct cli_dist {
    int unused;
};

/* The processes an MPI launcher says it started (OpenMPI, MPICH and Intel
 * MPI's Hydra, MVAPICH); 0 when none did. */
static long launcher_size(void)
{
    static const char *const vars[] = {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE",
                                       "MV2_COMM_WORLD_SIZE"};
    for (size_t i = 0; i < sizeof vars / sizeof vars[0]; i++) {
        const char *v = getenv(vars[i]);
        if (v && *v)
            return strtol(v, NULL, 10);
    }
    return 0;
}

dr_status cli_dist_start(int force, cli_dist **out, dr_error *err)
{
    *out = NULL;
    if (force)
        return dr_error_set(err, DR_ERR_UNSUPPORTED,
                            "--mpi: this dropref was built without MPI (meson setup "
                            "-Dmpi=enabled builds it with OpenMPI)");
    long n = launcher_size();
    if (n > 1)
        return dr_error_set(err, DR_ERR_UNSUPPORTED,
                            "started by an MPI launcher as one of %ld processes, but this dropref "
                            "was built without MPI (meson setup -Dmpi=enabled): each process "
                            "would render and write the whole image",
                            n);
    if (!(*out = calloc(1, sizeof **out)))
        return dr_error_set(err, DR_ERR_NOMEM, "out of memory");
    return DR_OK;
}

int cli_dist_active(const cli_dist *d)
{
    (void)d;
    return 0;
}

int cli_dist_ranks(const cli_dist *d)
{
    (void)d;
    return 1;
}

int cli_dist_is_root(const cli_dist *d)
{
    (void)d;
    return 1;
}

dr_status cli_dist_agree(cli_dist *d, dr_status mine, dr_error *err)
{
    (void)d;
    (void)err;
    return mine;
}

dr_status cli_dist_render(cli_dist *d, const dr_render_desc *desc, uint32_t tile_rows,
                          dr_progress_fn progress, void *progress_user, dr_image **out,
                          dr_error *err)
{
    (void)d;
    (void)tile_rows;
    dr_render_desc local = *desc;
    local.progress = progress;
    local.progress_user = progress_user;
    return dr_render(&local, out, err);
}

dr_status cli_dist_export_stats(const cli_dist *d, dr_stats *stats, dr_error *err)
{
    (void)d;
    (void)stats;
    (void)err;
    return DR_OK;
}

void cli_dist_finish(cli_dist *d) { free(d); }
