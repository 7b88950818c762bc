/* scene_load.c — what one scene load keeps beside its JSON: the error call
 * with a status, the memory budget the droplets and meshes draw on, and
 * the list of files the scene reads (for dr_scene_data.inputs). */
#include "scene_internal.h"

#include <errno.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

dr_status sc_fail(sc_ctx *ctx, dr_status status, const sc_path *path, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    dr_status s = jr_vfail(&ctx->json, status, path, fmt, ap);
    va_end(ap);
    return s;
}

dr_status sc_reserve(sc_ctx *ctx, const sc_path *path, size_t count, size_t elem_size,
                     const char *what)
{
    size_t limit = ctx->max_memory_bytes;
    size_t left = limit > ctx->memory_used ? limit - ctx->memory_used : 0;
    if (elem_size && count > left / elem_size)
        return sc_fail(ctx, DR_ERR_NOMEM, path,
                       "%zu %s need %.0f bytes, more than the %zu bytes left of the memory "
                       "limit (%zu bytes, dr_scene_load_desc.max_memory_bytes)",
                       count, what, (double)count * (double)elem_size, left, limit);
    ctx->memory_used += count * elem_size;
    return DR_OK;
}

dr_status sc_add_input(sc_ctx *ctx, const sc_path *path, const char *file)
{
    if (ctx->input_count == ctx->input_capacity) {
        size_t cap = ctx->input_capacity ? 2 * ctx->input_capacity : 8;
        char **grown = realloc(ctx->inputs, cap * sizeof *grown);
        if (!grown)
            return sc_fail(ctx, DR_ERR_NOMEM, path, "out of memory");
        ctx->inputs = grown;
        ctx->input_capacity = cap;
    }
    if (!(ctx->inputs[ctx->input_count] = strdup(file)))
        return sc_fail(ctx, DR_ERR_NOMEM, path, "out of memory");
    ctx->input_count++;
    return DR_OK;
}

dr_status sc_resolve_file(sc_ctx *ctx, const sc_path *path, const char *rel, char **out)
{
    size_t need;
    char *full;
    if (rel[0] == '/' || !ctx->base_dir || !ctx->base_dir[0]) {
        need = strlen(rel) + 1;
        full = malloc(need);
        if (!full)
            return sc_fail(ctx, DR_ERR_NOMEM, path, "out of memory");
        memcpy(full, rel, need);
    } else {
        need = strlen(ctx->base_dir) + 1 + strlen(rel) + 1;
        full = malloc(need);
        if (!full)
            return sc_fail(ctx, DR_ERR_NOMEM, path, "out of memory");
        snprintf(full, need, "%s/%s", ctx->base_dir, rel);
    }
    struct stat st;
    if (stat(full, &st) != 0) {
        dr_status s = sc_fail(ctx, DR_ERR_IO, path, "cannot open \"%s\": %s", full,
                              strerror(errno));
        free(full);
        return s;
    }
    if (!S_ISREG(st.st_mode) || access(full, R_OK) != 0) {
        dr_status s = sc_fail(ctx, DR_ERR_IO, path, "\"%s\" is not a readable file", full);
        free(full);
        return s;
    }
    dr_status s = sc_add_input(ctx, path, full);
    if (s) {
        free(full);
        return s;
    }
    *out = full;
    return DR_OK;
}
