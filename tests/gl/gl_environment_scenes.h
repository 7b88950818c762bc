/* gl_environment_scenes.h — the files test_gl_environment.c renders, in a
 * temporary directory it removes again: six 8×8 cube faces (R = s and
 * G = t as texel-centre gradients, B = face index / 5) and a 32×16 lat-long
 * (R in u, G in v) as EXR images, and one scene per view: a 100°
 * perspective camera at the origin looking along ±x, ±y or ±z, rolled about
 * the view axis (so no pixel centre lies on a face diagonal), no objects,
 * two droplets off the image centre. */
#ifndef DROPREF_TEST_GL_ENVIRONMENT_SCENES_H
#define DROPREF_TEST_GL_ENVIRONMENT_SCENES_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "dropref/dr_image.h"
#include "dropref/dr_types.h"
#include "harness.h"

enum { FACE_SIZE = 8, LL_WIDTH = 32, LL_HEIGHT = 16, IMAGE_SIZE = 64, MAX_FILES = 32 };

typedef struct temp_dir {
    char path[512];
    char files[MAX_FILES][64];
    int count;
} temp_dir;

static inline int temp_dir_create(temp_dir *d)
{
    const char *base = getenv("TMPDIR");
    memset(d, 0, sizeof *d);
    snprintf(d->path, sizeof d->path, "%s/dropref-gl-env-XXXXXX", base && base[0] ? base : "/tmp");
    return mkdtemp(d->path) != NULL;
}

static inline void temp_dir_path(const temp_dir *d, const char *name, char *out, size_t size)
{
    snprintf(out, size, "%s/%s", d->path, name);
}

static inline void temp_dir_remember(temp_dir *d, const char *name)
{
    if (th_check(d->count < MAX_FILES, "more than %d temporary files: %s is left behind", MAX_FILES, name))
        snprintf(d->files[d->count++], sizeof d->files[0], "%s", name);
}

static inline void temp_dir_remove(temp_dir *d)
{
    char path[1024];
    for (int i = 0; i < d->count; i++) {
        temp_dir_path(d, d->files[i], path, sizeof path);
        remove(path);
    }
    rmdir(d->path);
}

/* ------------------------------------------------------------- images */

/* Texel (i, j) of each image; j = 0 the top row. */
static inline double face_r(int i) { return (i + 0.5) / FACE_SIZE; }
static inline double face_g(int j) { return (j + 0.5) / FACE_SIZE; }
static inline double face_b(int face) { return (double)(float)(face / 5.0); }
static inline double ll_r(int i) { return (i + 0.5) / LL_WIDTH; }
static inline double ll_g(int j) { return (j + 0.5) / LL_HEIGHT; }
static const double ll_b = 0.3;

static inline int write_rgb_exr(temp_dir *d, const char *name, int w, int h, const float *r,
                                const float *g, const float *b)
{
    char path[1024];
    temp_dir_path(d, name, path, sizeof path);
    dr_exr_channel ch[3] = {{"R", r}, {"G", g}, {"B", b}};
    dr_exr_desc desc = {0};
    desc.width = w;
    desc.height = h;
    desc.channels = ch;
    desc.channel_count = 3;
    dr_error err = {0};
    int ok = th_check(dr_exr_write(path, &desc, &err) == DR_OK, "writing %s: %s", path, err.message);
    if (ok)
        temp_dir_remember(d, name);
    return ok;
}

static const char *const face_keys[DR_CUBE_FACE_COUNT] = {"px", "nx", "py", "ny", "pz", "nz"};

static inline int write_images(temp_dir *d)
{
    float r[LL_WIDTH * LL_HEIGHT], g[LL_WIDTH * LL_HEIGHT], b[LL_WIDTH * LL_HEIGHT];
    for (int f = 0; f < DR_CUBE_FACE_COUNT; f++) {
        for (int j = 0; j < FACE_SIZE; j++)
            for (int i = 0; i < FACE_SIZE; i++) {
                r[j * FACE_SIZE + i] = (float)face_r(i);
                g[j * FACE_SIZE + i] = (float)face_g(j);
                b[j * FACE_SIZE + i] = (float)face_b(f);
            }
        char name[32];
        snprintf(name, sizeof name, "face_%s.exr", face_keys[f]);
        if (!write_rgb_exr(d, name, FACE_SIZE, FACE_SIZE, r, g, b))
            return 0;
    }
    for (int j = 0; j < LL_HEIGHT; j++)
        for (int i = 0; i < LL_WIDTH; i++) {
            r[j * LL_WIDTH + i] = (float)ll_r(i);
            g[j * LL_WIDTH + i] = (float)ll_g(j);
            b[j * LL_WIDTH + i] = (float)ll_b;
        }
    return write_rgb_exr(d, "latlong.exr", LL_WIDTH, LL_HEIGHT, r, g, b);
}

static inline double dot3(dr_vec3 a, dr_vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }

typedef struct view {
    const char *name;
    double look[3], up[3]; /* up rolled about the view axis */
} view;

static const view views[] = {
    {"-z", {0, 0, -1}, {0.3, 1, 0}},  {"+z", {0, 0, 1}, {-0.4, 1, 0}},
    {"+x", {1, 0, 0}, {0, 1, 0.35}},  {"-x", {-1, 0, 0}, {0, 1, -0.3}},
    {"+y", {0, 1, 0}, {0.3, 0, -1}},  {"-y", {0, -1, 0}, {-0.35, 0, 1}},
};
enum { VIEW_COUNT = sizeof views / sizeof views[0] };

/* Two droplets off the image centre, placed in the view's own frame. */
static inline void view_droplets(const view *v, char *out, size_t size)
{
    dr_vec3 f = {v->look[0], v->look[1], v->look[2]}, u = {v->up[0], v->up[1], v->up[2]};
    dr_vec3 r = {f.y * u.z - f.z * u.y, f.z * u.x - f.x * u.z, f.x * u.y - f.y * u.x};
    double rl = sqrt(dot3(r, r));
    r.x /= rl, r.y /= rl, r.z /= rl;
    dr_vec3 up = {r.y * f.z - r.z * f.y, r.z * f.x - r.x * f.z, r.x * f.y - r.y * f.x};
    static const double local[2][4] = {{1.4, 1.0, 2.6, 1.0}, {-1.8, -1.3, 3.2, 0.9}};
    size_t len = (size_t)snprintf(out, size, "[");
    for (int k = 0; k < 2; k++) {
        const double *p = local[k];
        dr_vec3 c = {p[0] * r.x + p[1] * up.x + p[2] * f.x, p[0] * r.y + p[1] * up.y + p[2] * f.y,
                     p[0] * r.z + p[1] * up.z + p[2] * f.z};
        len += (size_t)snprintf(out + len, size - len, "%s[%.6f, %.6f, %.6f, %.6f]", k ? ", " : "",
                                c.x, c.y, c.z, p[3]);
    }
    snprintf(out + len, size - len, "]");
}

static inline int write_scene(temp_dir *d, const char *name, const char *environment, const view *v)
{
    char droplets[256], json[2048], path[1024];
    view_droplets(v, droplets, sizeof droplets);
    snprintf(json, sizeof json,
             "{\"format\": \"dropref-scene/1\","
             " \"camera\": {\"type\": \"perspective\", \"position\": [0, 0, 0],"
             "  \"look_at\": [%g, %g, %g], \"up\": [%g, %g, %g], \"fov_y_degrees\": 100,"
             "  \"near\": 0.1, \"far\": 40, \"width\": %d, \"height\": %d},"
             " \"liquid\": {\"n\": 1.33, \"absorption\": [0.9, 0.35, 0.1], \"diffuse\": [0.05, 0.07, 0.09],"
             "  \"roughness\": 0.3, \"specular_weight\": 1.0},"
             " \"light\": {\"direction\": [0.4, -0.6, -0.7], \"intensity\": [3, 3, 3]},"
             " \"environment\": %s, \"droplets\": %s, \"render\": {\"layers\": 2, \"lod_dp\": 0.5}}",
             v->look[0], v->look[1], v->look[2], v->up[0], v->up[1], v->up[2], IMAGE_SIZE,
             IMAGE_SIZE, environment, droplets);
    temp_dir_path(d, name, path, sizeof path);
    FILE *f = fopen(path, "wb");
    int ok = f && fputs(json, f) >= 0;
    ok = f && fclose(f) == 0 && ok;
    if (ok)
        temp_dir_remember(d, name);
    return th_check(ok, "writing %s", path);
}

#endif
