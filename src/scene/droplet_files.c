/* droplet_files.c — droplet files (dr_droplet_file.h) as a caller reads them
 * (dr_droplets_read) and as a scene's {"file": ...} source does: the same
 * readers (droplet_csv.c, droplet_f32.c), the scene's limits and memory
 * budget applied through droplet_alloc.c before anything is allocated, and
 * the reader's messages put after the scene's name and JSON path. */
#include "droplet_file_internal.h"
#include "scene_internal.h"

#include "base_memory.h"

#include <stdint.h>
#include <stdlib.h>

const char *const droplet_field_names[4] = {"x", "y", "z", "r"};

const char *dr_droplet_format_name(dr_droplet_format format)
{
    switch (format) {
    case DR_DROPLET_FORMAT_CSV:
        return "csv";
    case DR_DROPLET_FORMAT_F32:
        return "f32";
    }
    return NULL;
}

static dr_status read_format(const char *path, dr_droplet_format format,
                             const droplet_read_hooks *hooks, dr_droplet **out, size_t *count,
                             dr_error *err)
{
    if (format == DR_DROPLET_FORMAT_CSV)
        return droplet_csv_read(path, hooks, out, count, err);
    return droplet_f32_read(path, hooks, out, count, err);
}

/* --- dr_droplets_read ------------------------------------------------------ */

typedef struct plain_limits {
    const char *path;
    size_t max_droplets;
} plain_limits;

static dr_status plain_alloc(void *user, size_t n, dr_droplet **out, dr_error *err)
{
    const plain_limits *l = user;
    *out = NULL;
    if (n == 0)
        return DR_OK;
    if (n > l->max_droplets)
        return dr_error_set(err, DR_ERR_NOMEM,
                            "%s: %zu droplets exceed the limit of %zu "
                            "(dr_droplet_read_desc.max_droplets)",
                            l->path, n, l->max_droplets);
    if (!(*out = base_malloc_filled_later(n * sizeof **out)))
        return dr_error_set(err, DR_ERR_NOMEM, "%s: out of memory for %zu droplets", l->path, n);
    return DR_OK;
}

dr_status dr_droplets_read(const char *path, dr_droplet_format format,
                           const dr_droplet_read_desc *desc, dr_droplet **out, size_t *count,
                           dr_error *err)
{
    if (!out || !count)
        return dr_error_set(err, DR_ERR_INVALID, "dr_droplets_read: out or count is NULL");
    *out = NULL;
    *count = 0;
    if (!path)
        return dr_error_set(err, DR_ERR_INVALID, "dr_droplets_read: path is NULL");
    if (!dr_droplet_format_name(format))
        return dr_error_set(err, DR_ERR_INVALID, "dr_droplets_read: unknown format %d",
                            (int)format);
    plain_limits limits = {path, SIZE_MAX / sizeof(dr_droplet)};
    if (desc && desc->max_droplets)
        limits.max_droplets = desc->max_droplets;
    droplet_read_hooks hooks = {plain_alloc, &limits, desc ? desc->progress : NULL,
                                desc ? desc->progress_user : NULL};
    dr_status s = read_format(path, format, &hooks, out, count, err);
    if (s == DR_OK)
        dr_error_clear(err);
    return s;
}

/* --- a scene's droplet file ------------------------------------------------ */

typedef struct scene_limits {
    sc_ctx *ctx;
    const sc_path *path;
    int refused; /* sc_alloc_droplets failed: ctx->err already says why */
} scene_limits;

static dr_status scene_alloc(void *user, size_t n, dr_droplet **out, dr_error *err)
{
    scene_limits *l = user;
    (void)err;
    dr_status s = sc_alloc_droplets(l->ctx, l->path, n, out);
    l->refused = s != DR_OK;
    return s;
}

dr_status sc_droplets_file(sc_ctx *ctx, const sc_path *path, const char *file,
                           dr_droplet_format format, dr_droplet **out, size_t *count)
{
    scene_limits limits = {ctx, path, 0};
    droplet_read_hooks hooks = {scene_alloc, &limits, ctx->progress, ctx->progress_user};
    dr_error why;
    dr_error_clear(&why);
    dr_status s = read_format(file, format, &hooks, out, count, &why);
    if (s && !limits.refused)
        return sc_fail(ctx, s, path, "%s", why.message);
    return s;
}
