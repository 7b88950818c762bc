/* test_droplet_read.c — the droplet file reader's own cases
 * (dr_droplet_file.h): a CSV written by hand with odd spacing, "\r\n" and
 * blank lines over several read buffers and with a line longer than one,
 * against strtod line by line; a NUL byte named with its column; progress
 * (each step begun at 0, never going back, ended once, below 1 when it
 * failed); and the scene's hash and bounds against FNV-1a and fmin/fmax
 * computed here. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dropref/dr_droplet_file.h"
#include "dropref/dr_scene.h"
#include "droplet_test_util.h"
#include "harness.h"

/* A CSV written by hand: odd spacing, \r\n, blank lines, over several read
 * buffers, one line longer than a buffer; parsed here with strtod line by
 * line as the reference. */
static void check_buffers(tu_dir *dir, th_rng *rng)
{
    size_t cap = 6u << 20, len = 0, rows = 0;
    char *text = malloc(cap);
    dr_droplet *want = malloc(200000 * sizeof *want);
    if (!text || !want) {
        free(text);
        free(want);
        return;
    }
    len += (size_t)snprintf(text, cap, " x , y,z ,r\r\n");
    while (len < cap - (2u << 20) - 256 && rows < 200000) {
        dr_droplet d = {{2 * th_uniform(rng) - 1, th_uniform(rng), -th_uniform(rng)},
                        1e-3 + th_uniform(rng)};
        double u = th_uniform(rng);
        if (rows == 30000) { /* a line longer than the 1 MiB read buffer */
            memset(text + len, ' ', 1500000);
            len += 1500000;
        }
        len += (size_t)snprintf(text + len, cap - len, u < 0.3 ? "%.17g,%.6g, %.9g ,%.17g\r\n"
                                                       : u < 0.6 ? "\t%.3g,%.17g,%.17g,%.12g\n"
                                                                 : "%.17g,%.17g,%.17g,%.17g\n",
                                d.center.x, d.center.y, d.center.z, d.radius);
        if (u > 0.97)
            len += (size_t)snprintf(text + len, cap - len, u > 0.99 ? "\n" : "  \t \r\n");
        rows++;
    }
    /* the last line without its newline */
    len += (size_t)snprintf(text + len, cap - len, "1,2,3,0.25");
    rows++;
    tu_write_file(dir, "buffers.csv", text, len);
    /* the reference parse, line by line */
    size_t parsed = 0, differing = 0;
    char *p = strchr(text, '\n') + 1;
    text[len] = '\0';
    while (*p && parsed < rows) {
        char *nl = memchr(p, '\n', (size_t)(text + len - p));
        if (nl) /* one line at a time, so strtod never sees the rest */
            *nl = '\0';
        double v[4];
        char *q = p;
        int blank = 1;
        for (char *c = p; *c; c++)
            blank &= *c == ' ' || *c == '\t' || *c == '\r';
        if (!blank) {
            for (int k = 0; k < 4; k++) {
                v[k] = strtod(q, &q);
                q = strchr(q, ',') ? strchr(q, ',') + 1 : q;
            }
            want[parsed].center.x = v[0];
            want[parsed].center.y = v[1];
            want[parsed].center.z = v[2];
            want[parsed].radius = v[3];
            parsed++;
        }
        p = nl ? nl + 1 : p + strlen(p);
    }
    char path[1024];
    path_in(dir, "buffers.csv", path, sizeof path);
    dr_droplet *got = NULL;
    size_t n = 0;
    dr_error err;
    if (th_check(dr_droplets_read(path, DR_DROPLET_FORMAT_CSV, NULL, &got, &n, &err) == DR_OK,
                 "buffers.csv: %s", err.message)) {
        th_check(n == rows && parsed == rows, "buffers.csv: %zu droplets read, %zu written", n,
                 rows);
        for (size_t i = 0; i < n && i < rows; i++)
            differing += memcmp(&got[i], &want[i], sizeof got[i]) != 0;
        printf("buffers.csv: %.1f MB, %zu rows, one line of 1.5 MB\n", (double)len / 1e6, rows);
        th_measure_le("droplets differing from strtod line by line", (double)differing, 0.0);
    }
    free(got);
    free(want);
    /* "\r\n" lines, a blank one, the last line ended by "\r" alone. */
    tu_write_text(dir, "crlf.csv", "x,y,z,r\r\n\r\n1,2,3,0.5\r\n-1,-2,-3,0.25\r");
    path_in(dir, "crlf.csv", path, sizeof path);
    if (th_check(dr_droplets_read(path, DR_DROPLET_FORMAT_CSV, NULL, &got, &n, &err) == DR_OK,
                 "crlf.csv: %s", err.message))
        th_check(n == 2 && got[1].center.z == -3.0 && got[1].radius == 0.25,
                 "crlf.csv: %zu droplets, or their values differ", n);
    free(got);
    /* A NUL byte: named with its column, even after a complete row. */
    static const char nul_row[] = "x,y,z,r\n1,2,3,4\n1,2,3,4\0 junk\n";
    tu_write_file(dir, "nul.csv", nul_row, sizeof nul_row - 1);
    path_in(dir, "nul.csv", path, sizeof path);
    dr_status s = dr_droplets_read(path, DR_DROPLET_FORMAT_CSV, NULL, &got, &n, &err);
    th_check(s == DR_ERR_PARSE && strstr(err.message, "nul.csv:3:8: a NUL byte"),
             "a NUL byte after a row: %s", err.message);
    free(text);
}

typedef struct progress_log {
    int events, steps, begun, bad;
    int stages[8];
    double last_fraction;
    char what[256];
} progress_log;

static void on_progress(void *user, const dr_progress_event *e)
{
    progress_log *log = user;
    log->events++;
    if (!log->begun) {
        log->bad += e->fraction != 0.0 || e->seconds != 0.0 || e->last;
        log->begun = 1;
        log->last_fraction = 0.0;
        if (log->steps < 8)
            log->stages[log->steps] = (int)e->stage;
        snprintf(log->what, sizeof log->what, "%s", e->what);
    } else {
        log->bad += e->fraction < log->last_fraction || e->fraction > 1.0 || e->seconds < 0.0;
    }
    log->last_fraction = e->fraction;
    if (e->last) {
        log->begun = 0;
        log->steps++;
    }
}

static void check_progress(tu_dir *dir)
{
    char path[1024], scene_text[2048];
    path_in(dir, "round.csv", path, sizeof path);
    progress_log log;
    memset(&log, 0, sizeof log);
    dr_droplet_read_desc desc = {0, on_progress, &log};
    dr_droplet *d = NULL;
    size_t n = 0;
    dr_error err;
    th_check(dr_droplets_read(path, DR_DROPLET_FORMAT_CSV, &desc, &d, &n, &err) == DR_OK,
             "progress read: %s", err.message);
    free(d);
    th_check(log.steps == 1 && log.stages[0] == DR_PROGRESS_DROPLET_FILE && log.bad == 0 &&
                 log.last_fraction == 1.0 && !log.begun && strstr(log.what, "round.csv"),
             "read progress: %d steps, %d bad events, last fraction %g, what '%s'", log.steps,
             log.bad, log.last_fraction, log.what);
    memset(&log, 0, sizeof log);
    path_in(dir, "nul.csv", path, sizeof path);
    th_check(dr_droplets_read(path, DR_DROPLET_FORMAT_CSV, &desc, &d, &n, &err) != DR_OK,
             "nul.csv read");
    th_check(log.steps == 1 && log.bad == 0 && log.last_fraction < 1.0 && !log.begun,
             "a failed read ends its step below 1: %d steps, fraction %g", log.steps,
             log.last_fraction);
    memset(&log, 0, sizeof log);
    dr_scene_load_desc load = {0};
    load.progress = on_progress;
    load.progress_user = &log;
    dr_scene *sc = NULL;
    th_check(load_scene(dir, "round.f32", "f32", &load, &sc, &err, scene_text,
                        sizeof scene_text) == DR_OK,
             "progress scene: %s", err.message);
    th_check(log.steps == 2 && log.stages[0] == DR_PROGRESS_DROPLET_FILE &&
                 log.stages[1] == DR_PROGRESS_SCENE_HASH && log.bad == 0 && !log.begun,
             "scene progress: %d steps (%d, %d), %d bad events", log.steps, log.stages[0],
             log.stages[1], log.bad);
    printf("progress: %d events over the scene's %d steps\n", log.events, log.steps);

    /* The hash and bounds of that scene, computed here. */
    if (sc) {
        const dr_scene_data *s = dr_scene_get(sc);
        uint64_t h = UINT64_C(0xcbf29ce484222325);
        for (const char *c = scene_text; *c; c++)
            h = (h ^ (unsigned char)*c) * UINT64_C(0x100000001b3);
        double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
        double rmax = 0.0;
        for (size_t i = 0; i < s->droplet_count; i++) {
            const dr_droplet *p = &s->droplets[i];
            const double v[4] = {p->center.x, p->center.y, p->center.z, p->radius};
            for (int k = 0; k < 4; k++)
                for (int b = 0; b < 8; b++)
                    h = (h ^ ((bits(v[k]) >> (8 * b)) & 0xff)) * UINT64_C(0x100000001b3);
            for (int k = 0; k < 3; k++) {
                lo[k] = fmin(lo[k], v[k] - p->radius);
                hi[k] = fmax(hi[k], v[k] + p->radius);
            }
            rmax = fmax(rmax, p->radius);
        }
        th_check(s->hash == h, "scene hash %016llx, FNV-1a of the text and droplets %016llx",
                 (unsigned long long)s->hash, (unsigned long long)h);
        th_check(s->droplet_bounds_min.x == lo[0] && s->droplet_bounds_min.y == lo[1] &&
                     s->droplet_bounds_min.z == lo[2] && s->droplet_bounds_max.x == hi[0] &&
                     s->droplet_bounds_max.y == hi[1] && s->droplet_bounds_max.z == hi[2] &&
                     s->droplet_radius_max == rmax,
                 "the scene's droplet bounds differ from fmin/fmax");
        printf("scene hash %s over %zu droplets, as FNV-1a here\n", s->hash_hex,
               s->droplet_count);
    }
    dr_scene_destroy(sc);
}

int main(void)
{
    tu_dir dir;
    if (!th_check(tu_dir_create(&dir), "cannot create a temporary directory"))
        return th_finish("test_droplet_read");
    th_rng rng = th_rng_seeded(78);
    /* the files the progress checks read */
    enum { N = 20000 };
    dr_droplet *d = malloc(N * sizeof *d);
    for (int i = 0; d && i < N; i++)
        d[i] = (dr_droplet){{2 * th_uniform(&rng) - 1, th_uniform(&rng), th_uniform(&rng)},
                            1e-3 + 1e-2 * th_uniform(&rng)};
    char path[1024];
    dr_error err;
    path_in(&dir, "round.csv", path, sizeof path);
    own(&dir, "round.csv");
    th_check(d && dr_droplets_write(path, DR_DROPLET_FORMAT_CSV, d, N, &err) == DR_OK,
             "round.csv: %s", err.message);
    path_in(&dir, "round.f32", path, sizeof path);
    own(&dir, "round.f32");
    th_check(d && dr_droplets_write(path, DR_DROPLET_FORMAT_F32, d, N, &err) == DR_OK,
             "round.f32: %s", err.message);
    free(d);
    check_buffers(&dir, &rng);
    check_progress(&dir);
    tu_dir_remove(&dir);
    return th_finish("test_droplet_read");
}
