/* physical_backend.h — the physical backend's entry, for the backend table
 * (src/backends/backends.c). */
#ifndef DROPREF_PHYSICAL_BACKEND_H
#define DROPREF_PHYSICAL_BACKEND_H

#include "dropref/dr_physical.h"
#include "render_plan.h"

/* Renders the plan as physics (docs/model.md §13); options may be NULL. */
dr_status physical_backend_render(const render_plan *plan, const dr_physical_options *options,
                                  dr_render_result **out, dr_error *err);

#endif
