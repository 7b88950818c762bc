/* cpu_shell_internal.h — what the files of the CPU shell share. */
#ifndef DROPREF_RENDER_CPU_SHELL_INTERNAL_H
#define DROPREF_RENDER_CPU_SHELL_INTERNAL_H

#include <math.h>

#include "cpu_shell.h"

/* depth.Z, normal.*, id.id and layers.count of pixel p from the hits h of
 * its pixel-centre ray (docs/model.md §11). */
void cpu_store_aux(const render_plan *plan, const dr_ray *ray, const cpu_view_hits *h, size_t p,
                   const result_planes *pl);

#endif
