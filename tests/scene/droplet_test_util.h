/* droplet_test_util.h — what the droplet file tests share: a double's
 * bits, paths in the test directory, a whole file read back, a scene that
 * names a droplet file. */
#ifndef DROPREF_DROPLET_TEST_UTIL_H
#define DROPREF_DROPLET_TEST_UTIL_H

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dropref/dr_scene.h"
#include "scene_test_util.h"

static inline uint64_t bits(double v)
{
    uint64_t u;
    memcpy(&u, &v, sizeof u);
    return u;
}

static inline void path_in(const tu_dir *d, const char *name, char *out, size_t size)
{
    snprintf(out, size, "%s/%s", d->path, name);
}

/* Remembers a file for removal without writing it (the library does). */
static inline void own(tu_dir *d, const char *name)
{
    for (int i = 0; i < d->count; i++)
        if (strcmp(d->names[i], name) == 0)
            return;
    if (d->count < TU_MAX_FILES)
        snprintf(d->names[d->count++], sizeof d->names[0], "%s", name);
}

static inline char *read_all(const char *path, size_t *size)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *b = malloc((size_t)n + 1);
    if (b && fread(b, 1, (size_t)n, f) != (size_t)n) {
        free(b);
        b = NULL;
    }
    fclose(f);
    if (b) {
        b[n] = '\0';
        *size = (size_t)n;
    }
    return b;
}

/* The scene text of a droplet file, relative to the test directory. */
static inline dr_status load_scene(const tu_dir *d, const char *file, const char *format,
                            const dr_scene_load_desc *desc, dr_scene **out, dr_error *err,
                            char *text, size_t size)
{
    snprintf(text, size,
             "{\"format\": \"dropref-scene/1\","
             " \"camera\": {\"type\": \"perspective\", \"position\": [0, 0, 5], \"look_at\": [0, 0, 0],"
             "  \"fov_y_degrees\": 40, \"width\": 8, \"height\": 8},"
             " \"liquid\": {\"n\": 1.33}, \"light\": {\"direction\": [0, -1, 0], \"intensity\": [1, 1, 1]},"
             " \"environment\": {\"type\": \"constant\", \"color\": [1, 1, 1]},"
             " \"droplets\": {\"file\": \"%s\", \"format\": \"%s\"}}",
             file, format);
    return dr_scene_from_string(text, "file-test", d->path, desc, out, err);
}

#endif
