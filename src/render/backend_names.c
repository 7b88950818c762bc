/* backend_names.c — the names of the backends and of the GL backend's
 * geometries (metadata, the CLI, suites). */
#include <stdio.h>
#include <string.h>

#include "dropref/dr_gl.h"
#include "dropref/dr_render.h"

static const char *const backend_names[DR_BACKEND_COUNT] = {
    [DR_BACKEND_MODEL] = "model",
    [DR_BACKEND_GL] = "gl",
    [DR_BACKEND_PHYSICAL] = "physical",
};

const char *dr_backend_name(dr_backend backend)
{
    return (unsigned)backend < DR_BACKEND_COUNT ? backend_names[backend] : NULL;
}

dr_status dr_backend_from_name(const char *name, dr_backend *out, dr_error *err)
{
    char known[128] = "";
    size_t used = 0;
    for (int b = 0; b < DR_BACKEND_COUNT; b++) {
        if (name && strcmp(name, backend_names[b]) == 0) {
            *out = (dr_backend)b;
            return DR_OK;
        }
        int n = snprintf(known + used, sizeof known - used, "%s%s", b ? ", " : "",
                         backend_names[b]);
        if (n > 0 && (size_t)n < sizeof known - used)
            used += (size_t)n;
    }
    return dr_error_set(err, DR_ERR_INVALID, "unknown backend '%s' (one of %s)",
                        name ? name : "(null)", known);
}

const char *dr_gl_geometry_name(dr_gl_geometry geometry)
{
    switch (geometry) {
    case DR_GL_GEOMETRY_TESSELLATION: return "tessellation";
    case DR_GL_GEOMETRY_IMPOSTOR: return "impostor";
    case DR_GL_GEOMETRY_SCENE: break;
    }
    return NULL;
}
