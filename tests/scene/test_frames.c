/* test_frames.c — time series (docs/scene.md "Frames"): frame patterns
 * against hand-written expectations, droplet files named by a pattern
 * against the records this test wrote, the splash generator's clock against
 * ballistic motion (the second difference of three frames is g·Δt²), VoF
 * series (VTK files by pattern, OpenFOAM time directories by a time series)
 * against the cell this test filled, and the located errors of bad
 * patterns and missing frames. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Two of the vof tests' writers. */
#include "../vof/vof_test_mesh.h"
#include "../vof/vof_write_foam.h"
#include "../vof/vof_write_vtk_legacy.h"
#include "dropref/dr_droplet_file.h"
#include "dropref/dr_frames.h"
#include "dropref/dr_scene.h"
#include "harness.h"
#include "scene_test_util.h"

#define SCENE_HEAD                                                                                \
    "{\"format\": \"dropref-scene/1\","                                                           \
    " \"camera\": {\"type\": \"orthographic\", \"position\": [0, 0, 5], \"look_at\": [0, 0, 0],"  \
    " \"ortho_height\": 4, \"width\": 8, \"height\": 8},"                                         \
    " \"liquid\": {\"n\": 1.33}, \"light\": {\"direction\": [0, 0, -1], \"intensity\": [1, 1, 1]}," \
    " \"environment\": {\"type\": \"constant\", \"color\": [0.5, 0.5, 0.5]},"

/* --------------------------------------------------------------- patterns */

static void check_format(const char *pattern, int64_t frame, const char *want, int want_conv)
{
    char out[64];
    int conv = -1;
    dr_error err;
    dr_status st = dr_frame_format(pattern, frame, out, sizeof out, &conv, &err);
    if (th_check(st == DR_OK, "\"%s\" at frame %lld: %s", pattern, (long long)frame, err.message))
        th_check(strcmp(out, want) == 0 && conv == want_conv,
                 "\"%s\" at frame %lld: got \"%s\" (%d conversions), want \"%s\" (%d)", pattern,
                 (long long)frame, out, conv, want, want_conv);
    th_check(dr_frame_format_size(pattern) >= strlen(want) + 1,
             "\"%s\": dr_frame_format_size %zu < %zu", pattern, dr_frame_format_size(pattern),
             strlen(want) + 1);
}

static void check_format_error(const char *pattern, int64_t frame, size_t size, const char *needle)
{
    char out[64];
    dr_error err;
    dr_error_clear(&err);
    dr_status st = dr_frame_format(pattern, frame, out, size, NULL, &err);
    th_check(st == DR_ERR_INVALID && strstr(err.message, needle) != NULL,
             "\"%s\" at frame %lld: status %d, message '%s' lacks '%s'", pattern, (long long)frame,
             (int)st, err.message, needle);
}

static void test_patterns(void)
{
    check_format("drops.%04d.f32", 12, "drops.0012.f32", 1);
    check_format("drops.%d.f32", 12, "drops.12.f32", 1);
    check_format("drops.%d.f32", 0, "drops.0.f32", 1);
    check_format("%09d", DR_FRAME_MAX, "999999999", 1);
    check_format("%02d", 12345, "12345", 1); /* the width is a minimum */
    check_format("f%03d/d%01d.csv", 7, "f007/d7.csv", 2);
    check_format("100%%.csv", 3, "100%.csv", 0);
    check_format("plain.f32", -5, "plain.f32", 0); /* a literal ignores the frame */
    check_format("%%d", 3, "%d", 0);
    check_format_error("drops.%4d.f32", 1, 64, "character 7: \"%4d\" is not a frame conversion");
    check_format_error("drops.%x", 1, 64, "character 7: \"%x\"");
    check_format_error("drops.%010d", 1, 64, "character 7");
    check_format_error("drops.%00d", 1, 64, "character 7");
    check_format_error("drops%", 1, 64, "character 6: a \"%\" at the end");
    check_format_error("%d", -1, 64, "frame -1 is outside [0, 999999999]");
    check_format_error("%d", DR_FRAME_MAX + 1, 64, "frame 1000000000 is outside");
    check_format_error("%08d", 5, 8, "longer than 7 bytes");
    check_format_error("abcdefgh", 5, 8, "longer than 7 bytes");
}

/* ------------------------------------------------------- droplet files */

static dr_status load(const char *json, const tu_dir *d, int has_frame, int64_t frame,
                      dr_scene **scene, dr_error *err)
{
    dr_scene_load_desc desc = {0};
    desc.has_frame = has_frame;
    desc.frame = frame;
    return dr_scene_from_string(json, "frames.json", d->path, &desc, scene, err);
}

static void expect_error(const char *what, const char *json, const tu_dir *d, int has_frame,
                         int64_t frame, dr_status want, const char *n1, const char *n2)
{
    dr_scene *scene = NULL;
    dr_error err;
    dr_error_clear(&err);
    dr_status st = load(json, d, has_frame, frame, &scene, &err);
    th_check(st == want && strstr(err.message, n1) && (!n2 || strstr(err.message, n2)),
             "%s: status %d (want %d), message '%s' lacks '%s'%s%s", what, (int)st, (int)want,
             err.message, n1, n2 ? " or " : "", n2 ? n2 : "");
    if (st == want)
        printf("%-24s %s\n", what, err.message);
    dr_scene_destroy(scene);
}

/* Frame f's droplets: (f, k, -k, 0.1 + 0.01 k) for k < 2 + f, in float32,
 * written by the library's writer (dr_droplet_file.h). */
static int write_f32_frame(tu_dir *d, int frame)
{
    dr_droplet rec[8];
    int n = 2 + frame;
    for (int k = 0; k < n; k++) {
        rec[k].center.x = (double)(float)frame;
        rec[k].center.y = (double)(float)k;
        rec[k].center.z = (double)(float)-k;
        rec[k].radius = (double)(0.1f + 0.01f * (float)k);
    }
    char name[64], path[1024];
    snprintf(name, sizeof name, "drops.%04d.f32", frame);
    snprintf(path, sizeof path, "%s/%s", d->path, name);
    dr_error err;
    if (dr_droplets_write(path, DR_DROPLET_FORMAT_F32, rec, (size_t)n, &err) != DR_OK) {
        printf("%s\n", err.message);
        return 0;
    }
    if (d->count < TU_MAX_FILES) /* removed with the directory */
        snprintf(d->names[d->count++], sizeof d->names[0], "%s", name);
    return 1;
}

static void test_droplet_files(tu_dir *d)
{
    for (int f = 3; f <= 4; f++)
        th_check(write_f32_frame(d, f), "cannot write frame %d", f);
    th_check(tu_write_text(d, "drops_7.csv", "x,y,z,r\n1,2,3,0.5\n"), "cannot write the CSV");
    const char *json = SCENE_HEAD "\"droplets\": {\"file\": \"drops.%04d.f32\", \"format\": \"f32\"}}";
    for (int f = 3; f <= 4; f++) {
        dr_scene *scene = NULL;
        dr_error err;
        if (!th_check(load(json, d, 1, f, &scene, &err) == DR_OK, "frame %d: %s", f, err.message))
            continue;
        const dr_scene_data *s = dr_scene_get(scene);
        int ok = s->droplet_count == (size_t)(2 + f) && s->has_frame && s->frame == f &&
                 s->frame_dependent;
        for (size_t k = 0; ok && k < s->droplet_count; k++) {
            const dr_droplet *p = &s->droplets[k];
            ok = p->center.x == (double)(float)f && p->center.y == (double)(float)k &&
                 p->center.z == (double)(float)-(double)k &&
                 p->radius == (double)(0.1f + 0.01f * (float)k);
        }
        th_check(ok, "frame %d: %zu droplets or their values differ from the file written", f,
                 s->droplet_count);
        printf("frame %d: drops.%04d.f32, %zu droplets as written\n", f, f, s->droplet_count);
        dr_scene_destroy(scene);
    }
    dr_scene *scene = NULL;
    dr_error err;
    const char *csv = SCENE_HEAD "\"droplets\": {\"file\": \"drops_%d.csv\"}}";
    if (th_check(load(csv, d, 1, 7, &scene, &err) == DR_OK, "csv frame 7: %s", err.message)) {
        const dr_scene_data *s = dr_scene_get(scene);
        th_check(s->droplet_count == 1 && s->droplets[0].center.z == 3.0 &&
                     s->droplets[0].radius == 0.5,
                 "csv frame 7: the droplet differs from the file");
        dr_scene_destroy(scene);
    }
    expect_error("missing frame", json, d, 1, 5, DR_ERR_IO, "$.droplets.file (frame 5): cannot open",
                 "drops.0005.f32");
    expect_error("missing csv frame", csv, d, 1, 8, DR_ERR_IO, "$.droplets.file (frame 8)",
                 "drops_8.csv");
    expect_error("pattern without frame", json, d, 0, 0, DR_ERR_INVALID,
                 "frames.json: $.droplets.file: \"drops.%04d.f32\" is a frame pattern", "--frames");
    const char *bad = SCENE_HEAD "\"droplets\": {\"file\": \"drops.%4d.f32\", \"format\": \"f32\"}}";
    expect_error("bad pattern", bad, d, 1, 3, DR_ERR_INVALID,
                 "$.droplets.file: \"drops.%4d.f32\": character 7", "a frame conversion is %d or %0Nd with N = 1..9; write %% for a literal %");
    expect_error("frame out of range", json, d, 1, -1, DR_ERR_INVALID,
                 "dr_scene_load_desc.frame must be in [0, 999999999] (got -1)", NULL);
    /* A static scene loaded for a frame is the same scene. */
    const char *fixed = SCENE_HEAD "\"droplets\": [[0, 0, 0, 0.5]]}";
    dr_scene *a = NULL, *b = NULL;
    if (th_check(load(fixed, d, 1, 9, &a, &err) == DR_OK && load(fixed, d, 0, 0, &b, &err) == DR_OK,
                 "static scene: %s", err.message))
        th_check(!dr_scene_get(a)->frame_dependent && dr_scene_get(a)->has_frame &&
                     dr_scene_get(a)->hash == dr_scene_get(b)->hash,
                 "a static scene loaded for a frame differs from itself");
    dr_scene_destroy(a);
    dr_scene_destroy(b);
}

/* --------------------------------------------------------------- splash */

#define SPLASH(extra)                                                                             \
    SCENE_HEAD "\"droplets\": {\"generator\": \"splash\", \"seed\": 7, \"count\": 500,"           \
               " \"source\": [0, 0.05, 0], \"direction\": [0, 1, 1], \"speed\": 3,"                \
               " \"radius\": {\"median\": 0.002}, \"time_max\": 0.2" extra "}}"

static void test_splash(tu_dir *d)
{
    const double dt = 0.04, g = -9.81;
    const char *json = SPLASH(", \"frame_time\": 0.04");
    dr_scene *sc[3] = {NULL, NULL, NULL};
    dr_error err;
    int ok = 1;
    for (int f = 0; f < 3; f++)
        ok = ok && th_check(load(json, d, 1, 10 + f, &sc[f], &err) == DR_OK, "splash frame %d: %s",
                            10 + f, err.message);
    if (ok) {
        const dr_scene_data *s0 = dr_scene_get(sc[0]), *s1 = dr_scene_get(sc[1]),
                            *s2 = dr_scene_get(sc[2]);
        /* p(t) = start + v t + g t²/2: p(t+2Δ) − 2p(t+Δ) + p(t) = g Δ² along y,
         * 0 along x and z, whatever start, v and t are. */
        double worst = 0.0, worst_r = 0.0, moved = 0.0;
        for (size_t i = 0; i < s0->droplet_count; i++) {
            const dr_droplet *a = &s0->droplets[i], *b = &s1->droplets[i], *c = &s2->droplets[i];
            double ddx = c->center.x - 2 * b->center.x + a->center.x;
            double ddy = c->center.y - 2 * b->center.y + a->center.y - g * dt * dt;
            double ddz = c->center.z - 2 * b->center.z + a->center.z;
            worst = fmax(worst, fmax(fabs(ddx), fmax(fabs(ddy), fabs(ddz))));
            worst_r = fmax(worst_r, fabs(a->radius - c->radius));
            moved = fmax(moved, fabs(b->center.z - a->center.z));
        }
        th_measure_le("splash: |second difference - g dt^2| over 3 frames", worst, 1e-12);
        th_measure_le("splash: radius change between frames", worst_r, 0.0);
        th_check(moved > 0.05, "splash: droplets moved at most %g between frames", moved);
        th_check(s0->frame_dependent && s0->hash != s1->hash, "splash frames share a hash");
    }
    for (int f = 0; f < 3; f++)
        dr_scene_destroy(sc[f]);
    /* Without frame_time the frame changes nothing (and the clock adds 0). */
    dr_scene *a = NULL, *b = NULL;
    if (th_check(load(SPLASH(""), d, 1, 5, &a, &err) == DR_OK &&
                     load(SPLASH(""), d, 0, 0, &b, &err) == DR_OK,
                 "static splash: %s", err.message))
        th_check(dr_scene_get(a)->hash == dr_scene_get(b)->hash, "a static splash moved");
    dr_scene_destroy(a);
    dr_scene_destroy(b);
    /* Frame 0 of an animated splash is the static one. */
    if (th_check(load(json, d, 1, 0, &a, &err) == DR_OK && load(SPLASH(""), d, 0, 0, &b, &err) == DR_OK,
                 "splash frame 0: %s", err.message)) {
        const dr_scene_data *s = dr_scene_get(a), *t = dr_scene_get(b);
        th_check(memcmp(s->droplets, t->droplets, s->droplet_count * sizeof *s->droplets) == 0,
                 "frame 0 of the animated splash differs from the static splash");
    }
    dr_scene_destroy(a);
    dr_scene_destroy(b);
    expect_error("splash without frame", json, d, 0, 0, DR_ERR_INVALID,
                 "$.droplets.frame_time: depends on the frame", NULL);
    expect_error("splash frame_time <= 0", SPLASH(", \"frame_time\": 0"), d, 1, 1, DR_ERR_INVALID,
                 "$.droplets.frame_time: must be > 0", NULL);
}

/* ------------------------------------------------------------------ VoF */

enum { GRID = 4 };

/* A 4³ grid of unit-0.25 cells with one liquid cell, index `cell`. */
static void one_cell_alpha(double *alpha, int cell)
{
    for (int i = 0; i < GRID * GRID * GRID; i++)
        alpha[i] = i == cell ? 1.0 : 0.0;
}

static void cell_centre(int cell, double c[3])
{
    int x = cell % GRID, y = (cell / GRID) % GRID, z = cell / (GRID * GRID);
    c[0] = (x + 0.5) * 0.25;
    c[1] = (y + 0.5) * 0.25;
    c[2] = (z + 0.5) * 0.25;
}

static int droplet_at(const dr_scene *scene, int cell)
{
    const dr_scene_data *s = dr_scene_get(scene);
    double c[3];
    cell_centre(cell, c);
    double want_r = cbrt(3.0 * 0.25 * 0.25 * 0.25 / (4.0 * 3.14159265358979323846));
    return s->droplet_count == 1 && fabs(s->droplets[0].center.x - c[0]) < 1e-12 &&
           fabs(s->droplets[0].center.y - c[1]) < 1e-12 &&
           fabs(s->droplets[0].center.z - c[2]) < 1e-12 &&
           fabs(s->droplets[0].radius - want_r) < 1e-12;
}

static void build_grid_mesh(tw_mesh *m)
{
    memset(m, 0, sizeof *m);
    m->L = GRID;
    m->unit = 0.25;
    m->cells = malloc(sizeof(tw_cell) * GRID * GRID * GRID);
    for (int z = 0; z < GRID; z++)
        for (int y = 0; y < GRID; y++)
            for (int x = 0; x < GRID; x++)
                m->cells[m->n_cells++] = (tw_cell){{x, y, z}, {x + 1, y + 1, z + 1}};
    tw_mesh_build(m);
}

static void test_vof(tu_dir *d)
{
    double alpha[GRID * GRID * GRID];
    char path[1024];
    dr_error err;
    /* VTK files by pattern: frame f fills cell 5 f + 1 (removed below). */
    for (int f = 0; f < 3; f++) {
        one_cell_alpha(alpha, 5 * f + 1);
        snprintf(path, sizeof path, "%s/field_%d.vtk", d->path, f);
        th_check(tw_write_legacy(GRID, 0.25, alpha, path, 1, 0), "cannot write %s", path);
    }
    const char *vtk = SCENE_HEAD "\"droplets\": {\"vof\": \"field_%d.vtk\"}}";
    for (int f = 0; f < 3; f++) {
        dr_scene *scene = NULL;
        if (th_check(load(vtk, d, 1, f, &scene, &err) == DR_OK, "vtk frame %d: %s", f, err.message))
            th_check(droplet_at(scene, 5 * f + 1), "vtk frame %d: the droplet is not cell %d", f,
                     5 * f + 1);
        dr_scene_destroy(scene);
    }
    expect_error("missing vtk frame", vtk, d, 1, 3, DR_ERR_IO, "$.droplets.vof (frame 3)",
                 "field_3.vtk");

    /* An OpenFOAM case with times 0, 0.1, 0.2, 0.3 (time k fills cell 7 k + 2),
     * read as the series start 0, step 0.1: 3·0.1 is 0.30000000000000004,
     * which must still find "0.3". */
    tw_mesh m;
    build_grid_mesh(&m);
    char case_dir[600];
    snprintf(case_dir, sizeof case_dir, "%s/case", d->path);
    static const char *const times[] = {"0", "0.1", "0.2", "0.3"};
    for (int k = 0; k < 4; k++) {
        one_cell_alpha(alpha, 7 * k + 2);
        th_check(tw_write_foam(&m, alpha, case_dir, times[k], 0, -1), "cannot write time %s",
                 times[k]);
    }
    const char *foam = SCENE_HEAD
        "\"droplets\": {\"vof\": \"case\", \"time\": {\"start\": 0, \"step\": 0.1}}}";
    for (int f = 0; f < 4; f++) {
        dr_scene *scene = NULL;
        if (th_check(load(foam, d, 1, f, &scene, &err) == DR_OK, "openfoam frame %d: %s", f,
                     err.message))
            th_check(droplet_at(scene, 7 * f + 2) && dr_scene_get(scene)->frame_dependent,
                     "openfoam frame %d: the droplet is not cell %d (time %s)", f, 7 * f + 2,
                     times[f]);
        dr_scene_destroy(scene);
    }
    expect_error("missing time", foam, d, 1, 4, DR_ERR_INVALID,
                 "$.droplets.vof (frame 4): ", "no time directory 0.4 (times: 0 0.1 0.2 0.3)");
    expect_error("series without frame", foam, d, 0, 0, DR_ERR_INVALID,
                 "$.droplets.time: depends on the frame", NULL);
    const char *pattern_time = SCENE_HEAD "\"droplets\": {\"vof\": \"case\", \"time\": \"0.%d\"}}";
    dr_scene *scene = NULL;
    if (th_check(load(pattern_time, d, 1, 2, &scene, &err) == DR_OK, "time pattern: %s", err.message))
        th_check(droplet_at(scene, 7 * 2 + 2), "time pattern \"0.%%d\" at frame 2 read another time");
    dr_scene_destroy(scene);
    tw_mesh_free(&m);
    for (int f = 0; f < 3; f++) {
        snprintf(path, sizeof path, "%s/field_%d.vtk", d->path, f);
        remove(path);
    }
    char cmd[1200];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", case_dir);
    if (system(cmd) != 0)
        printf("note: could not remove %s\n", case_dir);
}

int main(void)
{
    test_patterns();
    tu_dir d;
    if (!th_check(tu_dir_create(&d), "cannot create a temporary directory"))
        return th_finish("scene_frames");
    test_droplet_files(&d);
    test_splash(&d);
    test_vof(&d);
    tu_dir_remove(&d);
    return th_finish("scene_frames");
}
