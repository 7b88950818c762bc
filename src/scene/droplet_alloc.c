/* droplet_alloc.c — the one allocation every droplet source (inline,
 * droplet_files.c, splash.c) goes through: the count is checked against
 * max_droplets and the memory budget before anything is allocated. */
#include "scene_internal.h"

#include <stdlib.h>

#include "base_memory.h"

dr_status sc_alloc_droplets(sc_ctx *ctx, const sc_path *path, size_t n, dr_droplet **out)
{
    *out = NULL;
    if (n == 0)
        return sc_fail(ctx, DR_ERR_INVALID, path, "must hold at least one droplet");
    if (n > ctx->max_droplets)
        return sc_fail(ctx, DR_ERR_NOMEM, path,
                       "%zu droplets exceed the limit of %zu (dr_scene_load_desc.max_droplets)",
                       n, ctx->max_droplets);
    dr_status s = sc_reserve(ctx, path, n, sizeof(dr_droplet), "droplets");
    if (s)
        return s;
    if (!(*out = base_malloc_filled_later(n * sizeof **out)))
        return sc_fail(ctx, DR_ERR_NOMEM, path, "out of memory for %zu droplets", n);
    return DR_OK;
}
