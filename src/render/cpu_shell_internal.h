/* cpu_shell_internal.h — what the files of the CPU shell share. */
#ifndef DROPREF_RENDER_CPU_SHELL_INTERNAL_H
#define DROPREF_RENDER_CPU_SHELL_INTERNAL_H

#include <math.h>

#include "cpu_shell.h"

/* depth.Z, normal.*, id.id and layers.count of pixel p from the hits h of
 * its pixel-centre ray (docs/model.md §11). */
void cpu_store_aux(const render_plan *plan, const dr_ray *ray, const cpu_view_hits *h, size_t p,
                   const result_planes *pl);

/* The splat pass (cpu_splat.c). */

/* The items whose splats may land in each row, in index order: row j's are
 * items[start[j] … start[j + 1] − 1]. */
typedef struct cpu_splat_index {
    size_t *start; /* height + 1 */
    uint32_t *items;
} cpu_splat_index;

/* Asks the backend where each item's splats may land. Fails with
 * DR_ERR_NOMEM when the index would take more than max_bytes (what the
 * scene left of its memory budget) or memory runs out, DR_ERR_INVALID for
 * more than 2³² items; the message names the scene. */
dr_status cpu_splat_index_build(const cpu_backend *b, const void *ctx, uint32_t height,
                                size_t max_bytes, const char *scene_name, cpu_splat_index *ix,
                                dr_error *err);
void cpu_splat_index_release(cpu_splat_index *ix);

/* What the splats of one round bring to the pixels of one row, and the
 * scratch to work it out. */
typedef struct cpu_splat_row {
    uint32_t width;
    int layers;
    dr_rgb *layer; /* width × layers: the splats' sums per radiance layer */
    dr_rgb *sum;   /* width: their beauty sum */
    /* width: Σ over items of (n Σ v² − (Σ v)²) / (n − 1), v an item's
     * beauty per sample in the pixel, n the round's samples (n = 1: Σ v²):
     * n² times the item's contribution to the variance of the round's
     * mean, without bias */
    dr_rgb *var;
    dr_rgb *item_sum, *item_sq; /* width: the item in hand */
    uint32_t *touched;          /* the pixels it has reached */
    unsigned char *mark;
} cpu_splat_row;

/* 0 when there is no memory. */
int cpu_splat_row_alloc(cpu_splat_row *r, uint32_t width, int layers);
void cpu_splat_row_free(cpu_splat_row *r);

/* Row j's splats of the samples [k0, k1): zeroes layer, sum and var, then
 * runs the row's items in index order and their samples in index order.
 * Returns the CPU seconds it took (the calling thread's). */
double cpu_splat_row_run(const cpu_backend *b, const void *ctx, const cpu_splat_index *ix,
                         uint32_t j, uint32_t k0, uint32_t k1, cpu_splat_row *r,
                         uint64_t *counters);

#endif
