/* cpu_splat.c — the splat pass of the CPU shell (cpu_shell.h): which items
 * may land in each row, and what one round of their samples brings to the
 * pixels of one row, summed in one order (items by index, then samples by
 * index) so that the bits depend on nothing but the items' samples. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "base_clock.h"
#include "cpu_shell_internal.h"
#include "render_rgb.h"

dr_status cpu_splat_index_build(const cpu_backend *b, const void *ctx, uint32_t height,
                                size_t max_bytes, const char *scene_name, cpu_splat_index *ix,
                                dr_error *err)
{
    memset(ix, 0, sizeof *ix);
    size_t items = b->splat_items(ctx);
    if (items > UINT32_MAX)
        return dr_error_set(err, DR_ERR_INVALID, "%s: %zu splat items, more than 2^32", scene_name,
                            items);
    ix->start = calloc((size_t)height + 1, sizeof *ix->start);
    if (!ix->start)
        return dr_error_set(err, DR_ERR_NOMEM, "%s: no memory for the splat rows", scene_name);
    /* Two passes: count per row, then fill in index order. */
    for (size_t i = 0; i < items; i++) {
        uint32_t first, last;
        if (!b->splat_rows(ctx, i, &first, &last) || first >= height || last < first)
            continue;
        if (last >= height)
            last = height - 1;
        for (uint32_t j = first; j <= last; j++)
            ix->start[j + 1]++;
    }
    for (uint32_t j = 0; j < height; j++)
        ix->start[j + 1] += ix->start[j];
    size_t total = ix->start[height];
    size_t bytes = total * sizeof *ix->items + ((size_t)height + 1) * sizeof *ix->start;
    if (bytes > max_bytes) {
        cpu_splat_index_release(ix);
        return dr_error_set(err, DR_ERR_NOMEM,
                            "%s: the splat pass's row index needs %zu bytes (%zu row entries), "
                            "%zu left of the scene's memory budget (max_memory_bytes)",
                            scene_name, bytes, total, max_bytes);
    }
    ix->items = malloc((total ? total : 1) * sizeof *ix->items);
    size_t *fill = malloc((size_t)height * sizeof *fill);
    if (!ix->items || !fill) {
        free(fill);
        cpu_splat_index_release(ix);
        return dr_error_set(err, DR_ERR_NOMEM, "%s: no memory for %zu splat row entries",
                            scene_name, total);
    }
    memcpy(fill, ix->start, (size_t)height * sizeof *fill);
    for (size_t i = 0; i < items; i++) {
        uint32_t first, last;
        if (!b->splat_rows(ctx, i, &first, &last) || first >= height || last < first)
            continue;
        if (last >= height)
            last = height - 1;
        for (uint32_t j = first; j <= last; j++)
            ix->items[fill[j]++] = (uint32_t)i;
    }
    free(fill);
    return DR_OK;
}

void cpu_splat_index_release(cpu_splat_index *ix)
{
    free(ix->start);
    free(ix->items);
    ix->start = NULL;
    ix->items = NULL;
}

int cpu_splat_row_alloc(cpu_splat_row *r, uint32_t width, int layers)
{
    memset(r, 0, sizeof *r);
    r->width = width;
    r->layers = layers;
    r->layer = malloc((size_t)width * (size_t)(layers > 0 ? layers : 1) * sizeof *r->layer);
    r->sum = malloc((size_t)width * sizeof *r->sum);
    r->var = malloc((size_t)width * sizeof *r->var);
    r->item_sum = calloc(width, sizeof *r->item_sum);
    r->item_sq = calloc(width, sizeof *r->item_sq);
    r->touched = malloc((size_t)width * sizeof *r->touched);
    r->mark = calloc(width, 1);
    if (!r->layer || !r->sum || !r->var || !r->item_sum || !r->item_sq || !r->touched ||
        !r->mark) {
        cpu_splat_row_free(r);
        return 0;
    }
    return 1;
}

void cpu_splat_row_free(cpu_splat_row *r)
{
    free(r->layer);
    free(r->sum);
    free(r->var);
    free(r->item_sum);
    free(r->item_sq);
    free(r->touched);
    free(r->mark);
    memset(r, 0, sizeof *r);
}

/* The pixel column of a splat in row j, or −1 when it lands elsewhere. */
static long splat_column(const cpu_splat *s, uint32_t j, uint32_t width)
{
    if (!(s->py >= (double)j && s->py < (double)j + 1.0))
        return -1;
    if (!(s->px >= 0.0 && s->px < (double)width))
        return -1;
    long i = (long)s->px;
    return i < (long)width ? i : -1; /* defensive: px just below width rounds up */
}

double cpu_splat_row_run(const cpu_backend *b, const void *ctx, const cpu_splat_index *ix,
                         uint32_t j, uint32_t k0, uint32_t k1, cpu_splat_row *r,
                         uint64_t *counters)
{
    double t0 = base_clock_thread_seconds();
    uint32_t width = r->width;
    int layers = r->layers;
    memset(r->layer, 0, (size_t)width * (size_t)layers * sizeof *r->layer);
    memset(r->sum, 0, (size_t)width * sizeof *r->sum);
    memset(r->var, 0, (size_t)width * sizeof *r->var);
    double n = (double)(k1 - k0);
    cpu_splat splats[CPU_MAX_SPLATS];
    long column[CPU_MAX_SPLATS];
    for (size_t e = ix->start[j]; e < ix->start[j + 1]; e++) {
        uint32_t item = ix->items[e];
        uint32_t touched = 0;
        for (uint32_t k = k0; k < k1; k++) {
            int count = b->splat_sample(ctx, item, k, j, splats, counters);
            if (count > CPU_MAX_SPLATS)
                count = CPU_MAX_SPLATS; /* defensive: the backend's bound */
            for (int s = 0; s < count; s++) {
                column[s] = splat_column(&splats[s], j, width);
                int q = splats[s].layer;
                if (column[s] < 0 || q < 0 || q >= layers) {
                    column[s] = -1;
                    continue;
                }
                dr_rgb *l = &r->layer[(size_t)column[s] * (size_t)layers + (size_t)q];
                *l = rgb_add(*l, splats[s].value);
            }
            /* The sample's beauty per pixel (its splats into one pixel
             * summed, in their order), for the item's sums and squares. */
            for (int s = 0; s < count; s++) {
                long i = column[s];
                if (i < 0)
                    continue;
                dr_rgb v = splats[s].value;
                for (int t = s + 1; t < count; t++)
                    if (column[t] == i) {
                        v = rgb_add(v, splats[t].value);
                        column[t] = -1;
                    }
                if (!r->mark[i]) {
                    r->mark[i] = 1;
                    r->touched[touched++] = (uint32_t)i;
                }
                r->item_sum[i] = rgb_add(r->item_sum[i], v);
                r->item_sq[i] = rgb_add(r->item_sq[i], rgb_mul(v, v));
            }
        }
        /* The item's sum into the pixels' and its variance term. */
        for (uint32_t t = 0; t < touched; t++) {
            uint32_t i = r->touched[t];
            dr_rgb s = r->item_sum[i], q = r->item_sq[i];
            dr_rgb v = n > 1.0 ? rgb_scale(rgb_add(rgb_scale(q, n), rgb_scale(rgb_mul(s, s), -1.0)),
                                           1.0 / (n - 1.0))
                               : q;
            v.r = v.r > 0.0 ? v.r : 0.0;
            v.g = v.g > 0.0 ? v.g : 0.0;
            v.b = v.b > 0.0 ? v.b : 0.0;
            r->sum[i] = rgb_add(r->sum[i], s);
            r->var[i] = rgb_add(r->var[i], v);
            r->item_sum[i] = r->item_sq[i] = rgb_all(0.0);
            r->mark[i] = 0;
        }
    }
    return base_clock_thread_seconds() - t0;
}
