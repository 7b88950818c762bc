/* scene_test_util.h — a temporary directory of files for the scene tests,
 * removed (file by file, then the directory) at the end. */
#ifndef DROPREF_SCENE_TEST_UTIL_H
#define DROPREF_SCENE_TEST_UTIL_H

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

enum { TU_MAX_FILES = 64 };

typedef struct tu_dir {
    char path[512];
    char names[TU_MAX_FILES][64];
    int count;
} tu_dir;

/* A fresh directory under $TMPDIR (or /tmp). Returns 1 on success. */
static int tu_dir_create(tu_dir *d)
{
    const char *base = getenv("TMPDIR");
    memset(d, 0, sizeof *d);
    snprintf(d->path, sizeof d->path, "%s/dropref-scene-test-XXXXXX",
             base && base[0] ? base : "/tmp");
    return mkdtemp(d->path) != NULL;
}

/* Writes n bytes to d/name (remembered for removal). Returns 1 on success. */
static int tu_write_file(tu_dir *d, const char *name, const void *bytes, size_t n)
{
    char path[1024];
    snprintf(path, sizeof path, "%s/%s", d->path, name);
    FILE *f = fopen(path, "wb");
    if (!f)
        return 0;
    int ok = fwrite(bytes, 1, n, f) == n;
    ok = (fclose(f) == 0) && ok;
    int known = 0;
    for (int i = 0; i < d->count; i++)
        if (strcmp(d->names[i], name) == 0)
            known = 1;
    if (!known && d->count < TU_MAX_FILES)
        snprintf(d->names[d->count++], sizeof d->names[0], "%s", name);
    return ok;
}

static int tu_write_text(tu_dir *d, const char *name, const char *text)
{
    return tu_write_file(d, name, text, strlen(text));
}

static void tu_dir_remove(tu_dir *d)
{
    char path[1024];
    for (int i = 0; i < d->count; i++) {
        snprintf(path, sizeof path, "%s/%s", d->path, d->names[i]);
        remove(path);
    }
    rmdir(d->path);
}

#endif
