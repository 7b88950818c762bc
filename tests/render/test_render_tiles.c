/* test_render_tiles.c — tiles at the render set-up (dr_tile_source): for
 * every CPU backend, the tiles of one source in a scrambled order and of
 * uneven sizes, with waits between them, on 1, 2 and 3 threads, and the
 * tiles split between two sources (two "processes") put together, are the
 * single-process image bit for bit in every channel; the pixels outside a
 * source's tiles stay zero; every handed tile is reported done exactly
 * once; a failing source, a tile outside the image and a source given to
 * the GL backend are refused with their messages. The physical backend's
 * splats (its camera connections) are part of what must match: its
 * reference must have splatted some. The MPI test
 * (tests/mpi/) checks the same over real processes. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dropref/dr_backend.h"
#include "dropref/dr_render.h"
#include "dropref/dr_scene.h"
#include "harness.h"

enum { MAX_TILES = 256 };

typedef struct fake_source {
    uint32_t first[MAX_TILES], count[MAX_TILES];
    int tiles, next_tile;
    int wait_every;   /* answer WAIT before every wait_every-th tile (0: never) */
    int asks, waits, polls;
    int done_rows[4096];
    int fail_next_at; /* fail when asked for tile k (-1: never) */
    int fail_done;    /* fail the first done() */
} fake_source;

static dr_status fake_next(void *user, dr_tile_answer *answer, uint32_t *first, uint32_t *count,
                           dr_error *err)
{
    fake_source *f = user;
    if (f->next_tile == f->fail_next_at)
        return dr_error_set(err, DR_ERR_IO, "the source failed at tile %d", f->next_tile);
    if (f->wait_every && f->asks++ % f->wait_every == 0) {
        f->waits++;
        *answer = DR_TILE_WAIT;
        return DR_OK;
    }
    if (f->next_tile == f->tiles) {
        *answer = DR_TILE_END;
        return DR_OK;
    }
    *answer = DR_TILE_NEXT;
    *first = f->first[f->next_tile];
    *count = f->count[f->next_tile];
    f->next_tile++;
    return DR_OK;
}

static dr_status fake_done(void *user, uint32_t first, uint32_t count, dr_error *err)
{
    fake_source *f = user;
    if (f->fail_done)
        return dr_error_set(err, DR_ERR_NOMEM, "done failed for rows %u..", first);
    for (uint32_t j = first; j < first + count; j++)
        f->done_rows[j]++;
    return DR_OK;
}

static dr_status fake_poll(void *user, dr_error *err)
{
    (void)err;
    ((fake_source *)user)->polls++;
    return DR_OK;
}

/* Tiles of 1..5 rows covering [0, height), listed in a scrambled order;
 * keep = -1 keeps all, 0 or 1 keeps the even or odd ones of the cut. */
static void cut_tiles(fake_source *f, uint32_t height, int keep)
{
    uint32_t first[MAX_TILES], count[MAX_TILES];
    int n = 0;
    for (uint32_t j = 0; j < height; n++) {
        uint32_t c = 1 + (uint32_t)(n * 7 % 5);
        if (c > height - j)
            c = height - j;
        first[n] = j;
        count[n] = c;
        j += c;
    }
    memset(f, 0, sizeof *f);
    f->fail_next_at = -1;
    /* Visit 0, 3, 6, ... then 1, 4, ... then 2, 5, ...: neighbours apart. */
    for (int phase = 0; phase < 3; phase++)
        for (int k = phase; k < n; k += 3)
            if (keep < 0 || k % 2 == keep) {
                f->first[f->tiles] = first[k];
                f->count[f->tiles] = count[k];
                f->tiles++;
            }
}

static dr_image *render_with(const dr_scene *scene, const char *backend, int threads,
                                     const char *options, fake_source *f, dr_status *status,
                                     dr_error *err, dr_stats *stats)
{
    dr_tile_source src = {fake_next, fake_done, fake_poll, f};
    dr_render_desc desc = {0};
    desc.scene = scene;
    desc.backend = backend;
    desc.threads = threads;
    desc.options = options;
    desc.tiles = f ? &src : NULL;
    desc.stats = stats;
    dr_image *r = NULL;
    *status = dr_render(&desc, &r, err);
    return r;
}

static dr_image *render(const dr_scene *scene, const char *backend, int threads,
                                fake_source *f, dr_status *status, dr_error *err)
{
    return render_with(scene, backend, threads, NULL, f, status, err, NULL);
}

/* Channels whose floats differ in their bits (memcmp); *compared = the
 * channels looked at. */
static int differing_channels(const dr_image *a, const dr_image *b,
                              size_t *compared, char *first_name, size_t size)
{
    size_t pixels = (size_t)dr_image_width(a) * (size_t)dr_image_height(a);
    int bad = 0;
    *compared = dr_image_channel_count(a);
    if (dr_image_channel_count(b) != *compared)
        return -1;
    for (size_t c = 0; c < *compared; c++) {
        const char *name = dr_image_channel_name(a, c);
        const float *x = dr_image_channel(a, name), *y = dr_image_channel(b, name);
        if (!y || memcmp(x, y, pixels * sizeof *x) != 0) {
            if (!bad)
                snprintf(first_name, size, "%s", name);
            bad++;
        }
    }
    return bad;
}

static void check_scene(const char *path, const char *backend)
{
    dr_scene *scene = NULL;
    dr_error err;
    if (!th_check(dr_scene_load(path, NULL, &scene, &err) == DR_OK, "%s", err.message))
        return;
    const char *bname = backend;
    uint32_t width = dr_scene_get(scene)->camera.width, height = dr_scene_get(scene)->camera.height;
    dr_status st;
    dr_stats *stats = NULL;
    if (!th_check(dr_stats_create(&stats, &err) == DR_OK, "%s", err.message)) {
        dr_scene_destroy(scene);
        return;
    }
    dr_image *ref = render_with(scene, backend, 2, NULL, NULL, &st, &err, stats);
    if (!th_check(st == DR_OK, "%s %s reference: %s", bname, path, err.message)) {
        dr_stats_destroy(stats);
        dr_scene_destroy(scene);
        return;
    }
    /* A backend's splat pass (cpu_shell.h) adds into other pixels than the
     * samples': the comparison below must see it at work. */
    double splats;
    if (dr_stats_number(stats, "physical.camera_paths", &splats)) {
        printf("%s %s: %.0f camera paths splatted\n", bname, path, splats);
        th_check(splats > 0, "%s %s: no splat to put to the test", bname, path);
    }
    dr_stats_destroy(stats);
    char name[64] = "";
    size_t compared = 0;
    for (int threads = 1; threads <= 3; threads++) {
        fake_source f;
        cut_tiles(&f, height, -1);
        f.wait_every = 3;
        dr_image *r = render(scene, backend, threads, &f, &st, &err);
        if (th_check(st == DR_OK, "%s tiles, %d threads: %s", bname, threads, err.message)) {
            int bad = differing_channels(ref, r, &compared, name, sizeof name);
            th_check(bad == 0, "%s %s: %d threads, %d scrambled tiles: %d of %zu channels differ "
                     "(first %s)", bname, path, threads, f.tiles, bad, compared, name);
            int once = 1;
            for (uint32_t j = 0; j < height; j++)
                once &= f.done_rows[j] == 1;
            th_check(once, "%s: a row was reported done other than once", bname);
            th_check(f.polls > 0, "%s: the source was never polled", bname);
            printf("%s %s: %d threads, %d tiles of 1..5 rows in scrambled order, %d waits: %zu "
                   "channels x %ux%u pixels identical to one process\n",
                   bname, path, threads, f.tiles, f.waits, compared, width, height);
        }
        dr_image_destroy(r);
    }
    /* Two "processes": the even tiles of the cut in one, the odd in the other. */
    fake_source half[2];
    dr_image *part[2];
    for (int p = 0; p < 2; p++) {
        cut_tiles(&half[p], height, p);
        part[p] = render(scene, backend, 2, &half[p], &st, &err);
        th_check(st == DR_OK, "%s half %d: %s", bname, p, err.message);
    }
    if (part[0] && part[1]) {
        size_t pixels = (size_t)width * height;
        size_t channels = dr_image_channel_count(ref);
        int merged_bad = 0, outside_nonzero = 0;
        for (size_t c = 0; c < channels; c++) {
            const char *cn = dr_image_channel_name(ref, c);
            const float *want = dr_image_channel(ref, cn);
            const float *a = dr_image_channel(part[0], cn),
                        *b = dr_image_channel(part[1], cn);
            for (size_t p = 0; p < pixels; p++) {
                uint32_t j = (uint32_t)(p / width);
                int in_a = half[0].done_rows[j] == 1;
                const float *from = in_a ? a : b, *other = in_a ? b : a;
                merged_bad += memcmp(&from[p], &want[p], sizeof want[p]) != 0;
                outside_nonzero += other[p] != 0.0f;
            }
        }
        th_check(merged_bad == 0, "%s %s: two halves put together differ in %d values", bname,
                 path, merged_bad);
        th_check(outside_nonzero == 0, "%s: %d values outside a source's tiles are not zero",
                 bname, outside_nonzero);
        printf("%s %s: %d + %d tiles of two sources put together: %s\n", bname, path,
               half[0].tiles, half[1].tiles, merged_bad ? "DIFFER" : "identical");
    }
    dr_image_destroy(part[0]);
    dr_image_destroy(part[1]);
    dr_image_destroy(ref);
    dr_scene_destroy(scene);
}

static void expect_failure(const char *what, const dr_scene *scene, const char *backend,
                           fake_source *f, dr_status want, const char *needle)
{
    dr_error err;
    dr_error_clear(&err);
    dr_status st;
    dr_image *r = render(scene, backend, 2, f, &st, &err);
    th_check(st == want && r == NULL && strstr(err.message, needle) != NULL,
             "%s: status %d (want %d), result %p, message '%s' lacks '%s'", what, (int)st,
             (int)want, (void *)r, err.message, needle);
    printf("%-28s %s\n", what, err.message);
    dr_image_destroy(r);
}

static void check_failures(const char *path)
{
    dr_scene *scene = NULL;
    dr_error err;
    if (!th_check(dr_scene_load(path, NULL, &scene, &err) == DR_OK, "%s", err.message))
        return;
    uint32_t height = dr_scene_get(scene)->camera.height;
    fake_source f;
    cut_tiles(&f, height, -1);
    f.fail_next_at = 4;
    expect_failure("source fails", scene, "model", &f, DR_ERR_IO,
                   "the source failed at tile 4");
    cut_tiles(&f, height, -1);
    f.fail_done = 1;
    expect_failure("done fails", scene, "model", &f, DR_ERR_NOMEM, "done failed");
    cut_tiles(&f, height, -1);
    f.first[2] = height - 1;
    f.count[2] = 2;
    char want[128];
    snprintf(want, sizeof want, "outside the image's rows [0, %u)", height);
    expect_failure("tile outside the image", scene, "model", &f, DR_ERR_INVALID, want);
    cut_tiles(&f, height, -1);
    f.count[0] = 0;
    expect_failure("empty tile", scene, "model", &f, DR_ERR_INVALID, "outside the image");
    cut_tiles(&f, height, -1);
    /* Every backend that does not render rows refuses a source. */
    for (size_t b = 0; b < dr_backend_count(); b++) {
        const dr_backend_info *info = dr_backend_at(b);
        if (info->caps & DR_BACKEND_CAP_ROWS)
            continue;
        char what[64], needle[128];
        snprintf(what, sizeof what, "%s with tiles", info->name);
        snprintf(needle, sizeof needle, "the %s backend renders the whole image at once",
                 info->name);
        cut_tiles(&f, height, -1);
        expect_failure(what, scene, info->name, &f, DR_ERR_UNSUPPORTED, needle);
    }
    /* Rounds to a target noise need every row in one process. */
    cut_tiles(&f, height, -1);
    dr_status st;
    dr_image *r = render_with(scene, "physical", 2, "target_noise=0.1", &f, &st, &err, NULL);
    th_check(st == DR_ERR_UNSUPPORTED && r == NULL && strstr(err.message, "target_noise"),
             "physical target noise with tiles: status %d, message '%s'", (int)st, err.message);
    printf("%-28s %s\n", "target noise with tiles", err.message);
    dr_image_destroy(r);
    dr_scene_destroy(scene);
}

int main(void)
{
    static const char *const scenes[] = {"splash.json", "layers_perspective.json"};
    char path[1024];
    /* Every backend that renders rows on the CPU takes tiles. */
    for (size_t b = 0; b < dr_backend_count(); b++)
        for (size_t s = 0; s < 2 && (dr_backend_at(b)->caps & DR_BACKEND_CAP_ROWS); s++) {
            snprintf(path, sizeof path, "%s/golden/scenes/%s", DROPREF_SOURCE_ROOT, scenes[s]);
            check_scene(path, dr_backend_at(b)->name);
        }
    snprintf(path, sizeof path, "%s/golden/scenes/splash.json", DROPREF_SOURCE_ROOT);
    check_failures(path);
    return th_finish("render_tiles");
}
