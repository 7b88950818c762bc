/* gl_backend.h — the GL backend's entry, for the backend table
 * (src/backends/backends.c). */
#ifndef DROPREF_GL_BACKEND_H
#define DROPREF_GL_BACKEND_H

#include "dropref/dr_gl.h"
#include "render_plan.h"

/* Renders the plan on OpenGL 4 (docs/model.md §12); gl may be NULL (the
 * defaults of dr_gl_options). */
dr_status gl_backend_render(const render_plan *plan, const dr_gl_options *gl, dr_render_result **out,
                    dr_error *err);

#endif
