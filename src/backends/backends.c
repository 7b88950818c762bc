/* backends.c — dr_render: one render plan for every backend, then the
 * backend's entry. */

#include "dropref/dr_render.h"
#include "gl_backend.h"
#include "model_backend.h"
#include "physical_backend.h"
#include "render_plan.h"

dr_status dr_render(const dr_render_desc *desc, dr_render_result **out, dr_error *err)
{
    *out = NULL;
    render_plan plan;
    dr_status st = render_plan_make(desc, &plan, err);
    if (st != DR_OK)
        return st;
    switch (plan.backend) {
    case DR_BACKEND_MODEL: return model_backend_render(&plan, out, err);
    case DR_BACKEND_GL: return gl_backend_render(&plan, desc->gl, out, err);
    case DR_BACKEND_PHYSICAL: return physical_backend_render(&plan, desc->physical, out, err);
    case DR_BACKEND_COUNT: break;
    }
    return dr_error_set(err, DR_ERR_INVALID, "render: unknown backend %d", (int)plan.backend);
}
