/* fuzz_common.c — see fuzz_common.h. */
#include "fuzz_common.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "dropref/dr_droplet_file.h"
#include "dropref/dr_image.h"
#include "dropref/dr_render.h"

static char dir[512];

/* The target's own input files, removed at exit with the helpers. */
static const char *const input_names[] = {
    "scene.json", "suite.json", "d.csv", "d.f32", "m.obj", "m.ply", "m.stl",
    "e.exr",      "e.hdr",      "e.png", "stderr.txt", NULL};

static void remove_dir(void)
{
    char path[1024];
    for (int i = 0; input_names[i]; i++) {
        snprintf(path, sizeof path, "%s/%s", dir, input_names[i]);
        unlink(path);
    }
    rmdir(dir);
}

static void write_helpers(void)
{
    char path[1024];
    /* Two droplets, as both droplet formats (the library's writer). */
    static const dr_droplet drops[2] = {{{0.0, 0.0, 0.0}, 0.5}, {{0.3, 0.2, 0.6}, 0.2}};
    dr_error err;
    snprintf(path, sizeof path, "%s/d.csv", dir);
    if (dr_droplets_write(path, DR_DROPLET_FORMAT_CSV, drops, 2, &err) != DR_OK)
        fprintf(stderr, "fuzz: %s\n", err.message);
    snprintf(path, sizeof path, "%s/d.f32", dir);
    if (dr_droplets_write(path, DR_DROPLET_FORMAT_F32, drops, 2, &err) != DR_OK)
        fprintf(stderr, "fuzz: %s\n", err.message);
    static const char obj[] = "v -1 -1 -1\nv 1 -1 -1\nv 0 1 -1\nf 1 2 3\n";
    fuzz_write("m.obj", obj, sizeof obj - 1, path, sizeof path);
    float texels[4 * 2];
    for (int i = 0; i < 8; i++)
        texels[i] = 0.25f * (float)(i % 4);
    dr_exr_channel ch[3] = {{"R", texels}, {"G", texels}, {"B", texels}};
    dr_exr_desc d = {0};
    d.width = 4;
    d.height = 2;
    d.channels = ch;
    d.channel_count = 3;
    snprintf(path, sizeof path, "%s/e.exr", dir);
    if (dr_exr_write(path, &d, &err) != DR_OK)
        fprintf(stderr, "fuzz: %s\n", err.message);
}

const char *fuzz_dir(void)
{
    if (dir[0])
        return dir;
    const char *base = getenv("TMPDIR");
    snprintf(dir, sizeof dir, "%s/dropref-fuzz-XXXXXX", base && base[0] ? base : "/tmp");
    if (!mkdtemp(dir)) {
        perror("fuzz: mkdtemp");
        abort(); /* the harness, not the input, is broken */
    }
    atexit(remove_dir);
    write_helpers();
    return dir;
}

int fuzz_write(const char *name, const void *data, size_t size, char *path, size_t path_size)
{
    snprintf(path, path_size, "%s/%s", fuzz_dir(), name);
    FILE *f = fopen(path, "wb");
    if (!f)
        return 0;
    int ok = fwrite(data, 1, size, f) == size;
    ok = fclose(f) == 0 && ok;
    return ok;
}

dr_scene_load_desc fuzz_scene_limits(void)
{
    dr_scene_load_desc d = {0};
    d.max_droplets = 100000;
    d.max_memory_bytes = (size_t)256 << 20;
    d.max_pixel_layers = (uint64_t)1 << 24;
    return d;
}

void fuzz_load_scene_text(const char *json, fuzz_outcome *out)
{
    dr_scene_load_desc limits = fuzz_scene_limits();
    out->scene = NULL;
    dr_error_clear(&out->err);
    out->status = dr_scene_from_string(json, "fuzz.json", fuzz_dir(), &limits, &out->scene,
                                       &out->err);
}

void fuzz_wrapper_scene(char *out, size_t size, const char *droplets, const char *objects,
                        const char *environment)
{
    snprintf(out, size,
             "{\"format\": \"dropref-scene/1\","
             " \"camera\": {\"type\": \"perspective\", \"position\": [0, 0.5, 4],"
             "  \"look_at\": [0, 0, 0], \"fov_y_degrees\": 40, \"width\": 8, \"height\": 8},"
             " \"liquid\": {\"n\": 1.33, \"absorption\": [0.2, 0.1, 0.05]},"
             " \"light\": {\"direction\": [-0.3, -1, -0.2], \"intensity\": [2, 2, 2]},"
             " \"environment\": %s, \"objects\": %s, \"droplets\": %s,"
             " \"render\": {\"spp\": 1, \"layers\": 2}}",
             environment ? environment : "{\"type\": \"constant\", \"color\": [0.3, 0.4, 0.5]}",
             objects ? objects : "[]", droplets ? droplets : "[[0, 0, 0, 0.5]]");
}

int fuzz_scene_renders_finite(const dr_scene *scene, int *rendered, dr_error *err)
{
    const dr_scene_data *s = dr_scene_get(scene);
    *rendered = 0;
    if ((uint64_t)s->camera.width * s->camera.height > 4096 || s->droplet_count > 10000)
        return 1;
    dr_render_desc desc = {0};
    desc.scene = scene;
    desc.threads = 1;
    desc.spp = 1;
    dr_image *r = NULL;
    dr_error why;
    dr_error_clear(&why);
    dr_status st = dr_render(&desc, &r, &why);
    if (st != DR_OK) {
        /* A reason the render names is an answer; the oracle's own refusal
         * to write a non-finite value (DR_ERR_NONFINITE) is the property
         * failing. */
        if (st == DR_ERR_NONFINITE) {
            *err = why;
            return 0;
        }
        return 1;
    }
    *rendered = 1;
    int ok = 1;
    size_t pixels = (size_t)s->camera.width * s->camera.height;
    for (size_t c = 0; ok && c < dr_image_channel_count(r); c++) {
        const char *name = dr_image_channel_name(r, c);
        const float *v = dr_image_channel(r, name);
        for (size_t p = 0; ok && p < pixels; p++)
            if (!isfinite(v[p])) {
                dr_error_set(err, DR_ERR_INVALID, "%s: channel %s pixel %zu is %g", s->name,
                             name, p, (double)v[p]);
                ok = 0;
            }
    }
    dr_image_destroy(r);
    return ok;
}
