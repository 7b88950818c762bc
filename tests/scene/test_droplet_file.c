/* test_droplet_file.c — droplet files written and read back
 * (dr_droplet_file.h; test_droplet_read.c has the reader's own cases).
 *
 *  - round trips: random droplets over the whole domain (signed zeros,
 *    subnormal centres, radii down to the rule's minimum, coordinates near
 *    its maximum) written as CSV read back bit for bit, through
 *    dr_droplets_read and through a scene; as f32 read back as exactly
 *    the float32 roundings. The bytes are held to independent encodings:
 *    each CSV cell to the snprintf text (%.15g/%.16g/%.17g, the first that
 *    strtod reads back), each f32 record to the float's little-endian bytes;
 *  - the writer's refusals (a droplet outside the rule, one that only
 *    float32 breaks), which leave the old file and no temporary file;
 *  - empty files, the reader's count limit, bad arguments.
 */
#include <dirent.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dropref/dr_droplet_file.h"
#include "dropref/dr_geometry_limits.h"
#include "dropref/dr_scene.h"
#include "harness.h"
#include "droplet_test_util.h"

static double pick(th_rng *r, int kind)
{
    double u = th_uniform(r);
    switch (kind) {
    case 0: return 2.0 * u - 1.0;
    case 1: return ldexp(u - 0.5, (int)(th_uniform(r) * 110) - 55); /* |x| < 2^54 < DR_COORDINATE_MAX */
    case 2: return (u - 0.5) * (0.2 * DR_COORDINATE_MAX); /* near DR_COORDINATE_MAX */
    case 3: return u < 0.5 ? -0.0 : 0.0;
    default: return (u - 0.5) * 1e-310; /* subnormal */
    }
}

static dr_droplet *random_droplets(th_rng *r, size_t n)
{
    dr_droplet *d = malloc(n * sizeof *d);
    for (size_t i = 0; d && i < n; i++) {
        d[i].center.x = pick(r, (int)(i % 5));
        d[i].center.y = pick(r, (int)((i / 5) % 5));
        d[i].center.z = pick(r, (int)((i / 25) % 5));
        double far = 1e-3 * DR_COORDINATE_MAX;
        int big = fabs(d[i].center.x) > far || fabs(d[i].center.y) > far ||
                  fabs(d[i].center.z) > far;
        d[i].radius = i % 7 == 0 ? DR_RADIUS_MIN * (1.0 + th_uniform(r))
                                 : exp(th_uniform(r) * (big ? 30.0 : 60.0) - 50.0);
    }
    return d;
}

static void reference_cell(double v, char *out)
{
    for (int p = 15; p <= 17; p++) {
        snprintf(out, 32, "%.*g", p, v);
        if (bits(strtod(out, NULL)) == bits(v))
            return;
    }
}

static void check_csv_round_trip(tu_dir *dir, const dr_droplet *d, size_t n)
{
    char path[1024], scene_text[2048];
    path_in(dir, "round.csv", path, sizeof path);
    own(dir, "round.csv");
    dr_error err;
    if (!th_check(dr_droplets_write(path, DR_DROPLET_FORMAT_CSV, d, n, &err) == DR_OK,
                  "csv write: %s", err.message))
        return;
    /* The text, cell by cell, against snprintf's. */
    size_t size = 0, bad_cells = 0;
    char *text = read_all(path, &size);
    if (!th_check(text && strncmp(text, "x,y,z,r\n", 8) == 0, "csv header"))
        return;
    char *p = text + 8;
    for (size_t i = 0; i < n; i++) {
        const double v[4] = {d[i].center.x, d[i].center.y, d[i].center.z, d[i].radius};
        for (int k = 0; k < 4; k++) {
            char want[32];
            reference_cell(v[k], want);
            size_t len = strlen(want), left = (size_t)(text + size - p);
            char sep = k < 3 ? ',' : '\n';
            /* memcmp and memchr: bounded, where a string function would
             * have the sanitizers scan the whole rest of the file */
            if (left <= len || memcmp(p, want, len) != 0 || p[len] != sep) {
                if (bad_cells++ < 5)
                    printf("FAIL: row %zu cell %d: want \"%s\", file has \"%.30s\"\n", i, k, want,
                           p);
                char *stop = memchr(p, sep, left);
                p = stop ? stop : text + size - 1;
            } else {
                p += len;
            }
            p++;
        }
    }
    th_measure_le("CSV cells differing from the snprintf reference", (double)bad_cells, 0.0);
    th_check((size_t)(p - text) == size, "csv: %zu bytes after the last row", size - (size_t)(p - text));
    free(text);

    dr_droplet *back = NULL;
    size_t count = 0, differing = 0;
    if (th_check(dr_droplets_read(path, DR_DROPLET_FORMAT_CSV, NULL, &back, &count, &err) == DR_OK,
                 "csv read: %s", err.message)) {
        for (size_t i = 0; i < n && count == n; i++)
            differing += bits(back[i].center.x) != bits(d[i].center.x) ||
                         bits(back[i].center.y) != bits(d[i].center.y) ||
                         bits(back[i].center.z) != bits(d[i].center.z) ||
                         bits(back[i].radius) != bits(d[i].radius);
        th_check(count == n, "csv: %zu droplets read, %zu written", count, n);
        th_measure_le("CSV droplets not read back bit for bit", (double)differing, 0.0);
    }
    free(back);
    dr_scene *sc = NULL;
    if (th_check(load_scene(dir, "round.csv", "csv", NULL, &sc, &err, scene_text,
                            sizeof scene_text) == DR_OK,
                 "csv scene: %s", err.message)) {
        const dr_scene_data *s = dr_scene_get(sc);
        th_check(s->droplet_count == n && memcmp(s->droplets, d, n * sizeof *d) == 0,
                 "the scene's droplets are not the written ones");
    }
    dr_scene_destroy(sc);
}

static void put_le(unsigned char *p, float v)
{
    uint32_t u;
    memcpy(&u, &v, sizeof u);
    for (int b = 0; b < 4; b++)
        p[b] = (unsigned char)(u >> (8 * b));
}

static void check_f32_round_trip(tu_dir *dir, const dr_droplet *d, size_t n)
{
    char path[1024];
    path_in(dir, "round.f32", path, sizeof path);
    own(dir, "round.f32");
    /* Droplets whose float32 rounding passes the rule (the writer refuses
     * the others; checked below). */
    dr_droplet *ok = malloc(n * sizeof *ok);
    size_t m = 0;
    for (size_t i = 0; ok && i < n; i++) {
        dr_droplet f = {{(double)(float)d[i].center.x, (double)(float)d[i].center.y,
                         (double)(float)d[i].center.z},
                        (double)(float)d[i].radius};
        if (dr_droplet_check(&f, NULL, NULL) == DR_OK)
            ok[m++] = d[i];
    }
    dr_error err;
    if (!ok || !th_check(dr_droplets_write(path, DR_DROPLET_FORMAT_F32, ok, m, &err) == DR_OK,
                         "f32 write: %s", err.message)) {
        free(ok);
        return;
    }
    size_t size = 0, bad_bytes = 0;
    unsigned char *bytes = (unsigned char *)read_all(path, &size);
    th_check(bytes && size == 16 * m, "f32: %zu bytes for %zu droplets", size, m);
    for (size_t i = 0; bytes && i < m && size == 16 * m; i++) {
        unsigned char want[16];
        put_le(want, (float)ok[i].center.x);
        put_le(want + 4, (float)ok[i].center.y);
        put_le(want + 8, (float)ok[i].center.z);
        put_le(want + 12, (float)ok[i].radius);
        bad_bytes += memcmp(want, bytes + 16 * i, 16) != 0;
    }
    free(bytes);
    th_measure_le("f32 records differing from the floats' little-endian bytes", (double)bad_bytes,
                  0.0);
    dr_droplet *back = NULL;
    size_t count = 0, differing = 0;
    if (th_check(dr_droplets_read(path, DR_DROPLET_FORMAT_F32, NULL, &back, &count, &err) == DR_OK,
                 "f32 read: %s", err.message)) {
        for (size_t i = 0; i < m && count == m; i++)
            differing += bits(back[i].center.x) != bits((double)(float)ok[i].center.x) ||
                         bits(back[i].center.y) != bits((double)(float)ok[i].center.y) ||
                         bits(back[i].center.z) != bits((double)(float)ok[i].center.z) ||
                         bits(back[i].radius) != bits((double)(float)ok[i].radius);
        th_check(count == m, "f32: %zu droplets read, %zu written", count, m);
        th_measure_le("f32 droplets not read back as their float32 roundings", (double)differing,
                      0.0);
    }
    printf("round trips: %zu droplets as CSV, %zu of them as f32\n", n, m);
    free(back);
    free(ok);
}

static size_t temporaries(const tu_dir *d)
{
    DIR *dir = opendir(d->path);
    size_t n = 0;
    struct dirent *e;
    while (dir && (e = readdir(dir)))
        n += strstr(e->d_name, ".tmp") != NULL;
    if (dir)
        closedir(dir);
    return n;
}

static void expect_refusal(tu_dir *dir, dr_droplet_format format, const dr_droplet *d,
                           size_t n, const char *needle)
{
    char path[1024];
    path_in(dir, "kept.csv", path, sizeof path);
    tu_write_text(dir, "kept.csv", "old contents\n");
    dr_error err;
    dr_status s = dr_droplets_write(path, format, d, n, &err);
    size_t size = 0;
    char *text = read_all(path, &size);
    th_check(s == DR_ERR_INVALID && strstr(err.message, needle) && strstr(err.message, path),
             "write refusal: status %d, message '%s' lacks '%s'", (int)s, err.message, needle);
    th_check(text && strcmp(text, "old contents\n") == 0, "a refused write replaced the file");
    th_check(temporaries(dir) == 0, "a refused write left a temporary file");
    printf("refused: %s\n", err.message);
    free(text);
}

static void check_refusals(tu_dir *dir)
{
    dr_droplet d[10];
    for (int i = 0; i < 10; i++)
        d[i] = (dr_droplet){{i, 0, 0}, 0.5};
    d[7].radius = 0.0;
    expect_refusal(dir, DR_DROPLET_FORMAT_CSV, d, 10, "droplet 7, field r: radius 0 is not a "
                                                       "finite positive number");
    d[7].radius = 0.5;
    d[3].center.y = INFINITY;
    expect_refusal(dir, DR_DROPLET_FORMAT_F32, d, 10, "droplet 3, field y: centre (3, inf, 0) is "
                                                       "not finite");
    d[3].center.y = 0.0;
    d[5].radius = 1e-50; /* a double the rule takes, 0 in float32 */
    expect_refusal(dir, DR_DROPLET_FORMAT_F32, d, 10, "droplet 5, field r: rounded to float32, "
                                                       "radius 0 is not a finite positive number "
                                                       "(it does not fit float32: write CSV)");
    dr_error err;
    char path[1024];
    path_in(dir, "r.csv", path, sizeof path);
    th_check(dr_droplets_write(path, (dr_droplet_format)7, d, 10, &err) == DR_ERR_INVALID &&
                 strstr(err.message, "unknown format"),
             "unknown format: %s", err.message);
    th_check(dr_droplets_write(path, DR_DROPLET_FORMAT_CSV, NULL, 3, &err) == DR_ERR_INVALID,
             "NULL droplets with a count accepted");
    path_in(dir, "no-such-dir/r.csv", path, sizeof path);
    th_check(dr_droplets_write(path, DR_DROPLET_FORMAT_CSV, d, 1, &err) == DR_ERR_IO &&
                 strstr(err.message, "no-such-dir"),
             "a missing directory: %s", err.message);
}

static void check_empty_and_limits(tu_dir *dir)
{
    char csv[1024], f32[1024], scene_text[2048];
    path_in(dir, "empty.csv", csv, sizeof csv);
    path_in(dir, "empty.f32", f32, sizeof f32);
    own(dir, "empty.csv");
    own(dir, "empty.f32");
    dr_error err;
    dr_droplet one = {{0, 0, 0}, 1};
    th_check(dr_droplets_write(csv, DR_DROPLET_FORMAT_CSV, &one, 0, &err) == DR_OK &&
                 dr_droplets_write(f32, DR_DROPLET_FORMAT_F32, NULL, 0, &err) == DR_OK,
             "writing no droplets: %s", err.message);
    size_t size = 9;
    char *text = read_all(csv, &size);
    th_check(text && strcmp(text, "x,y,z,r\n") == 0, "an empty CSV is its header");
    free(text);
    text = read_all(f32, &size);
    th_check(text && size == 0, "an empty f32 file has %zu bytes", size);
    free(text);
    for (int f = 0; f < 2; f++) {
        dr_droplet *d = &one;
        size_t n = 99;
        th_check(dr_droplets_read(f ? f32 : csv, f ? DR_DROPLET_FORMAT_F32 : DR_DROPLET_FORMAT_CSV,
                                  NULL, &d, &n, &err) == DR_OK &&
                     d == NULL && n == 0,
                 "an empty file reads as no droplets: %s", err.message);
        dr_scene *sc = NULL;
        dr_status s = load_scene(dir, f ? "empty.f32" : "empty.csv", f ? "f32" : "csv", NULL, &sc,
                                 &err, scene_text, sizeof scene_text);
        th_check(s == DR_ERR_INVALID && sc == NULL &&
                     strstr(err.message, "$.droplets.file: must hold at least one droplet"),
                 "a scene takes an empty droplet file: %s", err.message);
    }
    /* The count limit, before anything is allocated. */
    dr_droplet three[3] = {{{0, 0, 0}, 1}, {{1, 0, 0}, 1}, {{2, 0, 0}, 1}};
    char path[1024];
    path_in(dir, "three.csv", path, sizeof path);
    own(dir, "three.csv");
    dr_droplets_write(path, DR_DROPLET_FORMAT_CSV, three, 3, &err);
    dr_droplet_read_desc desc = {2, NULL, NULL};
    dr_droplet *d = NULL;
    size_t n = 0;
    dr_status s = dr_droplets_read(path, DR_DROPLET_FORMAT_CSV, &desc, &d, &n, &err);
    th_check(s == DR_ERR_NOMEM && d == NULL && strstr(err.message, "3 droplets exceed the limit of 2"),
             "the count limit: %s", err.message);
    desc.max_droplets = 3;
    s = dr_droplets_read(path, DR_DROPLET_FORMAT_CSV, &desc, &d, &n, &err);
    th_check(s == DR_OK && n == 3 && d[2].center.x == 2.0, "3 droplets at a limit of 3: %s",
             err.message);
    free(d);
    s = dr_droplets_read(path, (dr_droplet_format)9, NULL, &d, &n, &err);
    th_check(s == DR_ERR_INVALID && strstr(err.message, "unknown format"), "unknown format: %s",
             err.message);
    path_in(dir, "missing.csv", path, sizeof path);
    s = dr_droplets_read(path, DR_DROPLET_FORMAT_CSV, NULL, &d, &n, &err);
    th_check(s == DR_ERR_IO && strstr(err.message, "missing.csv"), "a missing file: %s",
             err.message);
    s = dr_droplets_read(dir->path, DR_DROPLET_FORMAT_F32, NULL, &d, &n, &err);
    th_check(s == DR_ERR_IO && strstr(err.message, "not a regular file"), "a directory: %s",
             err.message);
}

int main(void)
{
    tu_dir dir;
    if (!th_check(tu_dir_create(&dir), "cannot create a temporary directory"))
        return th_finish("test_droplet_file");
    th_rng rng = th_rng_seeded(77);
    size_t n = 60000;
    dr_droplet *d = random_droplets(&rng, n);
    if (d) {
        check_csv_round_trip(&dir, d, n);
        check_f32_round_trip(&dir, d, n);
    }
    free(d);
    check_refusals(&dir);
    check_empty_and_limits(&dir);
    th_check(temporaries(&dir) == 0, "temporary files left behind");
    tu_dir_remove(&dir);
    return th_finish("test_droplet_file");
}
