/* model_backend.h — the model backend's entry, for the backend table
 * (src/backends/backends.c). */
#ifndef DROPREF_MODEL_BACKEND_H
#define DROPREF_MODEL_BACKEND_H

#include "render_plan.h"

/* Renders the plan with the double-precision model (docs/model.md §8–§11). */
dr_status model_backend_render(const render_plan *plan, dr_render_result **out, dr_error *err);

#endif
