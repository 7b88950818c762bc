/* bench_scale.c — one render over MPI ranks (src/mpi/, docs/scale.md):
 * strong scaling on this machine, the gather's cost, and what the measured
 * per-tile cost predicts for 64 ranks.
 *
 * How to run (built with -Dmpi=enabled, never by `meson test`):
 *
 *     meson setup build-mpi -Dmpi=enabled --buildtype=release
 *     ninja -C build-mpi bench/scale/bench_scale
 *     mpirun -np 2 --oversubscribe build-mpi/bench/scale/bench_scale [--quick]
 *         [--droplets N] [--width W] [--height H] [--spp S] [--ranks-model P]
 *
 * It needs two ranks. Every rank builds the demo scene (a tyre throwing a
 * splash, N = 200 000 droplets, 640×360, 16 spp; --quick: 20 000, 320×180,
 * 8 spp), which is the replicated cost: the load and the BVH build happen
 * on every rank. After one untimed render (Embree's and the allocator's
 * first-use costs), each rank on one thread (so "ranks" are cores):
 *
 *   no tiles  dr_render on rank 0;
 *   local     dr_render on rank 0 with the same tiles from a source in the
 *             process (no MPI);
 *   1 rank    the MPI layer on a communicator of rank 0 alone: what MPI
 *             adds against "local", and the per-tile costs;
 *   2 ranks   both ranks: strong scaling, the gather (bytes, seconds);
 *
 * all with the tile rows the default would pick for P = 64 ranks (so the
 * measured tiles are the ones the prediction schedules), interleaved over
 * 5 rounds (--quick: 3), the best of each kept. The prediction
 * for P ranks (--ranks-model, default 64): the measured tiles handed out in
 * order to whichever rank is free first (the queue's rule), each costing
 * max(its time, the ask/answer round trip measured here), plus the
 * replicated load and BVH build, plus the gather of (P−1)/P of the image at
 * the gather bandwidth measured here (shared memory: a network's is lower,
 * and the table says what 1.25 GB/s, 10 GbE, would cost). Also the bytes per
 * droplet every rank holds (the scene's array, Embree's peak), hence how
 * many droplets fit a 24 GiB node with replicated data.
 * Prints markdown.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "dropref/dr_render.h"
#include "dropref/dr_scene.h"
#include "mpi_tiles.h"

static double now_seconds(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int compare_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

typedef struct options {
    size_t droplets;
    uint32_t width, height, spp;
    int ranks_model;
    int quick;
} options;

static int parse(int argc, char **argv, options *o)
{
    memset(o, 0, sizeof *o);
    o->droplets = 200000;
    o->width = 640;
    o->height = 360;
    o->spp = 16;
    o->ranks_model = 64;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        const char *v = i + 1 < argc ? argv[i + 1] : NULL;
        if (strcmp(a, "--quick") == 0) {
            o->quick = 1;
            o->droplets = 20000;
            o->width = 320;
            o->height = 180;
            o->spp = 8;
        } else if (v && strcmp(a, "--droplets") == 0) {
            o->droplets = strtoul(v, NULL, 10), i++;
        } else if (v && strcmp(a, "--width") == 0) {
            o->width = (uint32_t)strtoul(v, NULL, 10), i++;
        } else if (v && strcmp(a, "--height") == 0) {
            o->height = (uint32_t)strtoul(v, NULL, 10), i++;
        } else if (v && strcmp(a, "--spp") == 0) {
            o->spp = (uint32_t)strtoul(v, NULL, 10), i++;
        } else if (v && strcmp(a, "--ranks-model") == 0) {
            o->ranks_model = atoi(v), i++;
        } else {
            return 0;
        }
    }
    return o->droplets > 0 && o->width > 0 && o->height > 0 && o->spp > 0 && o->ranks_model > 1;
}

/* The round trip of a one-integer ask and answer between ranks 0 and 1,
 * with the same sleeping waits the tile protocol uses. */
static double round_trip(MPI_Comm comm, int rank, int trips)
{
    int32_t v = 0;
    double t0 = now_seconds();
    for (int k = 0; k < trips; k++) {
        MPI_Request req;
        if (rank == 1) {
            MPI_Send(&v, 1, MPI_INT32_T, 0, 1, comm);
            MPI_Irecv(&v, 1, MPI_INT32_T, 0, 2, comm, &req);
        } else {
            MPI_Irecv(&v, 1, MPI_INT32_T, 1, 1, comm, &req);
        }
        /* A sleeping wait, as mt_wait does. */
        long ns = 2000;
        for (int done = 0; !done;) {
            MPI_Test(&req, &done, MPI_STATUS_IGNORE);
            if (!done) {
                struct timespec p = {0, ns};
                nanosleep(&p, NULL);
                ns = ns < 1000000L ? 2 * ns : ns;
            }
        }
        if (rank == 0)
            MPI_Send(&v, 1, MPI_INT32_T, 1, 2, comm);
    }
    return (now_seconds() - t0) / trips;
}

/* One render over comm; its wall time and stats replace *best_wall and
 * *best when it is faster (rank 0 decides, the others follow). */
static void run_mpi(MPI_Comm comm, const dr_render_desc *desc, uint32_t tile_rows,
                    double *best_wall, mpi_tiles_stats *best)
{
    mpi_tiles_desc td = {0};
    td.comm = comm;
    td.tile_rows = tile_rows;
    mpi_tiles_stats st;
    dr_image *r = NULL;
    dr_error err;
    double t0 = now_seconds();
    if (mpi_tiles_render(&td, desc, &r, &st, &err) != DR_OK) {
        fprintf(stderr, "mpi render: %s\n", err.message);
        MPI_Abort(MPI_COMM_WORLD, 1);
    }
    double wall = now_seconds() - t0;
    dr_image_destroy(r);
    int rank;
    MPI_Comm_rank(comm, &rank);
    int32_t better = rank == 0 && wall < *best_wall;
    MPI_Bcast(&better, 1, MPI_INT32_T, 0, comm);
    if (better) {
        mpi_tiles_stats_release(best);
        *best = st;
        *best_wall = wall;
    } else {
        mpi_tiles_stats_release(&st);
    }
}

/* Rank 1 → rank 0: `bytes` in the gather's 64 MiB chunks and its waits;
 * bytes per second, on rank 0. */
static double transfer(MPI_Comm comm, int rank, size_t bytes)
{
    unsigned char *buf = calloc(bytes, 1);
    if (!buf)
        return 0.0;
    const size_t chunk = (size_t)64 << 20;
    MPI_Barrier(comm);
    double t0 = now_seconds();
    for (size_t at = 0; at < bytes; at += chunk) {
        int n = (int)(bytes - at < chunk ? bytes - at : chunk);
        if (rank == 0) { /* as the gather: rank 0 blocks, the sender sleeps */
            MPI_Recv(buf + at, n, MPI_BYTE, 1, 3, comm, MPI_STATUS_IGNORE);
            continue;
        }
        MPI_Request req;
        MPI_Isend(buf + at, n, MPI_BYTE, 0, 3, comm, &req);
        long ns = 2000;
        for (int done = 0; !done;) {
            MPI_Test(&req, &done, MPI_STATUS_IGNORE);
            if (!done) {
                struct timespec p = {0, ns};
                nanosleep(&p, NULL);
                ns = ns < 1000000L ? 2 * ns : ns;
            }
        }
    }
    double s = now_seconds() - t0;
    free(buf);
    return s > 0.0 ? (double)bytes / s : 0.0;
}

/* The same tiles in the same order in one process, without MPI: what the
 * MPI layer adds is the 1-rank run against this. */
typedef struct local_tiles {
    uint32_t next, height, rows;
} local_tiles;

static dr_status local_next(void *user, dr_tile_answer *answer, uint32_t *first, uint32_t *count,
                            dr_error *err)
{
    (void)err;
    local_tiles *t = user;
    if (t->next >= t->height) {
        *answer = DR_TILE_END;
        return DR_OK;
    }
    *answer = DR_TILE_NEXT;
    *first = t->next;
    *count = t->height - t->next < t->rows ? t->height - t->next : t->rows;
    t->next += *count;
    return DR_OK;
}

/* One dr_render of desc (with `tiles` when not NULL) into stats (cleared
 * first); keeps the best wall time and its pixel-loop time. */
static void run_local(const dr_render_desc *desc, const dr_tile_source *tiles, double *best_wall,
                      double *best_pixels, dr_stats *stats)
{
    dr_render_desc d = *desc;
    d.tiles = tiles;
    dr_stats_clear(stats);
    d.stats = stats;
    dr_image *r = NULL;
    dr_error err;
    double t0 = now_seconds();
    if (dr_render(&d, &r, &err) != DR_OK) {
        fprintf(stderr, "local render: %s\n", err.message);
        MPI_Abort(MPI_COMM_WORLD, 1);
    }
    double wall = now_seconds() - t0;
    if (wall < *best_wall) {
        *best_wall = wall;
        *best_pixels = dr_stats_number_or(stats, "render.pixel_seconds", wall);
    }
    dr_image_destroy(r);
}

/* The queue's rule on P ranks: tile k goes to the rank free first; a tile
 * costs at least the round trip that brings the next one. */
static double schedule(const double *cost, uint32_t n, int ranks, double trip)
{
    double *free_at = calloc((size_t)ranks, sizeof *free_at);
    double end = 0.0;
    for (uint32_t k = 0; k < n; k++) {
        int best = 0;
        for (int r = 1; r < ranks; r++)
            if (free_at[r] < free_at[best])
                best = r;
        free_at[best] += fmax(cost[k], trip);
        end = fmax(end, free_at[best]);
    }
    free(free_at);
    return end;
}

int main(int argc, char **argv)
{
    int provided = 0;
    MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
    int rank = 0, size = 1;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
    options o;
    if (!parse(argc, argv, &o) || size < 2) {
        if (rank == 0)
            fprintf(stderr, "usage: mpirun -np 2 bench_scale [--quick] [--droplets N] [--width W] "
                            "[--height H] [--spp S] [--ranks-model P]\n");
        MPI_Finalize();
        return 2;
    }
    MPI_Comm one, two;
    MPI_Comm_split(MPI_COMM_WORLD, rank == 0 ? 0 : MPI_UNDEFINED, rank, &one);
    MPI_Comm_split(MPI_COMM_WORLD, rank < 2 ? 0 : MPI_UNDEFINED, rank, &two);

    /* The replicated part: every rank builds the scene. */
    dr_scene_demo_desc dd = {0};
    dd.droplet_count = o.droplets;
    dd.width = o.width;
    dd.height = o.height;
    dr_scene *scene = NULL;
    dr_error err;
    double t0 = now_seconds();
    if (dr_scene_demo(&dd, &scene, &err) != DR_OK) {
        fprintf(stderr, "rank %d: %s\n", rank, err.message);
        MPI_Abort(MPI_COMM_WORLD, 1);
    }
    double load_s = now_seconds() - t0;
    dr_render_desc desc = {0};
    desc.scene = scene;
    desc.threads = 1;
    desc.spp = o.spp;
    uint32_t tile_rows = mpi_tiles_default_rows(o.height, o.ranks_model);
    {
        dr_render_desc warm = desc;
        warm.spp = 1;
        dr_image *r = NULL;
        if (dr_render(&warm, &r, &err) != DR_OK) {
            fprintf(stderr, "rank %d: %s\n", rank, err.message);
            MPI_Abort(MPI_COMM_WORLD, 1);
        }
        dr_image_destroy(r);
    }

    /* The three runs interleaved, `reps` rounds, the best of each kept: on
     * a machine other work shares, a burst of load then hits one round of
     * all three rather than one of them. */
    int reps = o.quick ? 3 : 5;
    double base_s = 1e300, base_pixels_s = 1e300, build_s = 1e300;
    long long embree_bytes = 0;
    size_t image_bytes = 0;
    double one_s = 1e300, two_s = 1e300;
    mpi_tiles_stats s1, s2;
    memset(&s1, 0, sizeof s1);
    memset(&s2, 0, sizeof s2);
    double local_s = 1e300, local_pixels_s = 1e300;
    for (int k = 0; k < reps; k++) {
        if (rank == 0) {
            dr_stats *st = NULL;
            if (dr_stats_create(&st, &err) != DR_OK) {
                fprintf(stderr, "bench_scale: %s\n", err.message);
                MPI_Abort(MPI_COMM_WORLD, 1);
            }
            run_local(&desc, NULL, &base_s, &base_pixels_s, st);
            double b = dr_stats_number_or(st, "render.build_seconds", 0.0);
            build_s = b < build_s ? b : build_s;
            embree_bytes = (long long)dr_stats_number_or(st, "render.embree_peak_bytes", 0.0);
            image_bytes = (size_t)dr_stats_number_or(st, "render.image_bytes", 0.0);
            local_tiles lt = {0, o.height, tile_rows};
            dr_tile_source src = {local_next, NULL, NULL, &lt};
            run_local(&desc, &src, &local_s, &local_pixels_s, st);
            dr_stats_destroy(st);
            run_mpi(one, &desc, tile_rows, &one_s, &s1);
        }
        mpi_barrier(MPI_COMM_WORLD);
        if (rank < 2)
            run_mpi(two, &desc, tile_rows, &two_s, &s2);
        mpi_barrier(MPI_COMM_WORLD);
    }
    uint64_t image_u64 = image_bytes;
    MPI_Bcast(&image_u64, 1, MPI_UINT64_T, 0, MPI_COMM_WORLD);
    image_bytes = (size_t)image_u64;
    double trip = 0.0, bandwidth = 0.0;
    if (rank < 2) {
        trip = round_trip(two, rank, o.quick ? 200 : 1000);
        for (int k = 0; k < 3; k++) { /* the first pays the buffers' page faults */
            double b = transfer(two, rank, image_bytes);
            bandwidth = b > bandwidth ? b : bandwidth;
        }
    }
    mpi_barrier(MPI_COMM_WORLD);

    if (rank == 0) {
        const dr_scene_data *sd = dr_scene_get(scene);
        double mib = 1024.0 * 1024.0;
        size_t channels = image_bytes / sizeof(float) / ((size_t)o.width * o.height);
        printf("## One render over MPI ranks (%s)\n\n", o.quick ? "--quick" : "default");
        FILE *la = fopen("/proc/loadavg", "r");
        double load1 = -1.0;
        if (la) {
            if (fscanf(la, "%lf", &load1) != 1)
                load1 = -1.0;
            fclose(la);
        }
        printf("Machine: %ld online cores, load average %.2f at the end (other work on the "
               "cores makes every figure noisier).\n\n",
               sysconf(_SC_NPROCESSORS_ONLN), load1);
        printf("Demo scene: %zu droplets, %ux%u, %u spp, %zu float channels = %.1f MiB per "
               "image; one thread per rank; tiles of %u rows (the default for %d ranks), %u "
               "tiles; best of %d runs each.\n\n",
               sd->droplet_count, o.width, o.height, o.spp, channels, (double)image_bytes / mib,
               tile_rows, o.ranks_model, s1.tiles, reps);
        printf("| run | ranks | wall s | pixels s | gather s | gathered MiB | pixels vs 1 rank |\n");
        printf("|---|---|---|---|---|---|---|\n");
        printf("| dr_render, no tiles | 1 | %.3f | %.3f | | | |\n", base_s, base_pixels_s);
        printf("| dr_render, the same tiles, no MPI | 1 | %.3f | %.3f | | | |\n", local_s,
               local_pixels_s);
        printf("| MPI layer, 1 rank | 1 | %.3f | %.3f | %.4f | %.1f | 1.00 |\n", one_s,
               s1.tiles_seconds, s1.gather_seconds, (double)s1.gather_bytes / mib);
        printf("| MPI layer, 2 ranks | 2 | %.3f | %.3f | %.4f | %.1f | %.2f |\n\n", two_s,
               s2.tiles_seconds, s2.gather_seconds, (double)s2.gather_bytes / mib,
               s1.tiles_seconds / s2.tiles_seconds);
        printf("\"wall\": the whole call, set-up (BVH build) included; \"pixels\": the pixel "
               "loop, or from rank 0's first tile to the last tile done anywhere. On a machine "
               "shared with other work, the no-tiles row can be the slowest: its calling thread "
               "sleeps in pthread_join while a tile render's wakes every millisecond, and a "
               "loaded scheduler gives the waking process more of the core.\n\n");
        for (int r = 0; s2.per_rank && r < 2; r++)
            printf("- 2 ranks: rank %d rendered %u tiles (%u rows); its dr_render %.3f s, of "
                   "which %.3f s set-up (BVH build) before its first tile\n",
                   r, s2.per_rank[r].tiles, s2.per_rank[r].rows, s2.per_rank[r].render_seconds,
                   s2.per_rank[r].setup_seconds);
        printf("- strong scaling of the pixels, 1 -> 2 ranks: %.2fx (efficiency %.0f%%); the "
               "MPI layer on 1 rank against the same tiles without MPI: %+.1f%%\n",
               s1.tiles_seconds / s2.tiles_seconds,
               50.0 * s1.tiles_seconds / s2.tiles_seconds,
               100.0 * (s1.tiles_seconds / local_pixels_s - 1.0));
        printf("- gather in the 2-rank run: %.2f MiB in %.4f s (with placing the rows into the "
               "image)\n",
               (double)s2.gather_bytes / mib, s2.gather_seconds);
        double gather_latency =
            bandwidth > 0 ? s2.gather_seconds - (double)s2.gather_bytes / bandwidth : 0.0;
        if (gather_latency < 0.0)
            gather_latency = 0.0;
        printf("- one image (%.1f MiB) rank 1 -> rank 0 in the gather's chunks: %.2f GB/s (shared "
               "memory, best of 3); the 2-rank gather beyond that bandwidth: %.4f s (the "
               "\"send\" reaching a sleeping rank, fresh buffers' page faults, placing the rows)\n",
               (double)image_bytes / mib, bandwidth / 1e9, gather_latency);
        printf("- ask/answer round trip: %.1f us (sleeping waits)\n", 1e6 * trip);
        printf("- replicated on every rank: scene load %.3f s, BVH build %.3f s\n\n", load_s,
               build_s);

        /* The per-tile costs and what they predict. */
        uint32_t n = s1.own_tiles;
        double *sorted = malloc((n ? n : 1) * sizeof *sorted);
        double sum = 0.0;
        for (uint32_t k = 0; k < n; k++) {
            sorted[k] = s1.tile_seconds[k];
            sum += s1.tile_seconds[k];
        }
        qsort(sorted, n, sizeof *sorted, compare_double);
        int P = o.ranks_model;
        printf("### Per-tile cost (1 rank, 1 thread) and the prediction for %d ranks\n\n", P);
        if (n) {
            printf("%u tiles of %u rows: min %.3f ms, median %.3f ms, max %.3f ms, sum %.3f s\n\n",
                   n, tile_rows, 1e3 * sorted[0], 1e3 * sorted[n / 2], 1e3 * sorted[n - 1], sum);
            /* The tiles in the queue's order (top to bottom). */
            double *cost = calloc(n, sizeof *cost);
            for (uint32_t k = 0; k < n; k++)
                cost[s1.tile_first[k] / tile_rows] = s1.tile_seconds[k];
            double makespan = schedule(cost, n, P, trip);
            double share = (double)image_bytes * (P - 1) / P;
            /* Rank 0 tells every rank "send" at once, then takes them one after
             * the other: one latency, then the bytes at rank 0's bandwidth. */
            double gather_p = gather_latency + (bandwidth > 0 ? share / bandwidth : 0.0);
            double gather_net = gather_latency + share / 1.25e9;
            double fixed = load_s + build_s;
            double t1 = fixed + sum;
            double tp = fixed + makespan + gather_p, tp_net = fixed + makespan + gather_net;
            printf("| %d ranks, predicted | seconds |\n|---|---|\n", P);
            printf("| pixels: the measured tiles, list-scheduled | %.4f (ideal sum/P %.4f) |\n",
                   makespan, sum / P);
            printf("| replicated load + BVH build (every rank) | %.3f |\n", fixed);
            printf("| gather of %.1f MiB at %.2f GB/s (measured) / 1.25 GB/s (10 GbE) | %.4f / "
                   "%.4f |\n",
                   share / mib, bandwidth / 1e9, gather_p, gather_net);
            printf("| total | %.3f / %.3f |\n", tp, tp_net);
            printf("| 1 rank, the same terms | %.3f |\n", t1);
            printf("| speedup, efficiency | %.1fx, %.0f%% / %.1fx, %.0f%% |\n", t1 / tp,
                   100.0 * t1 / tp / P, t1 / tp_net, 100.0 * t1 / tp_net / P);
            printf("| pixels alone: speedup, efficiency | %.1fx, %.0f%% |\n\n", sum / makespan,
                   100.0 * sum / makespan / P);
            free(cost);
        }
        free(sorted);

        /* The scene's array (the tracer borrows it) and the BVH. */
        double scene_bytes = (double)sd->droplet_count * sizeof(dr_droplet);
        double per_droplet = (scene_bytes + (double)embree_bytes) / (double)sd->droplet_count;
        double node = 24.0 * 1024 * 1024 * 1024;
        printf("### Replicated data\n\n");
        printf("Every rank holds the droplets (%zu B each in the scene) and their BVH (Embree "
               "peak %.1f B per droplet here, with the meshes; the default --tracer-memory "
               "fast): %.1f B per droplet, and a whole %.1f MiB image. A 24 GiB node running "
               "one rank fits %.3g droplets; k ranks on one node each hold their own copy, so "
               "1/k of that.\n",
               sizeof(dr_droplet), (double)embree_bytes / (double)sd->droplet_count, per_droplet,
               (double)image_bytes / mib, (node - (double)image_bytes) / per_droplet);
    }
    mpi_tiles_stats_release(&s1);
    mpi_tiles_stats_release(&s2);
    dr_scene_destroy(scene);
    if (one != MPI_COMM_NULL)
        MPI_Comm_free(&one);
    if (two != MPI_COMM_NULL)
        MPI_Comm_free(&two);
    MPI_Finalize();
    return 0;
}
