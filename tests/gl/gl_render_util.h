/* gl_render_util.h — a GL render in a test through the pipeline itself
 * (pipeline_internal.h), so the test can read the render's figures
 * (gl_stats) and the culling pass's kept droplets; the options are the
 * backend's text options (dr_backend.h), as dr_render takes them. */
#ifndef DROPREF_GL_RENDER_UTIL_H
#define DROPREF_GL_RENDER_UTIL_H

#include <stdio.h>

#include "backend.h"
#include "pipeline_internal.h"

/* "geometry=...,no_cull,..." of the given settings into buf. */
static inline const char *gru_options(char *buf, size_t size, gl_geometry geometry, int no_cull,
                                      int no_cascade, int exact_normal)
{
    static const char *const words[] = {"scene", "tessellation", "impostor"};
    snprintf(buf, size, "geometry=%s%s%s%s", words[geometry], no_cull ? ",no_cull" : "",
             no_cascade ? ",no_cascade" : "", exact_normal ? ",exact_normal" : "");
    return buf;
}

/* Renders desc (its backend set to "gl") with the figures into st and the
 * kept droplets into kept_mask (both may be NULL). The result is what
 * dr_render would return, bit for bit. */
static inline dr_status gru_render(const dr_render_desc *desc, gl_stats *st,
                                   unsigned char *kept_mask, dr_image **out,
                                   dr_error *err)
{
    *out = NULL;
    const dr_backend_info *info;
    dr_status s = dr_backend_find("gl", &info, err);
    if (s != DR_OK)
        return s;
    dr_render_desc d = *desc;
    d.backend = "gl";
    render_plan plan;
    if ((s = render_plan_make(&d, backend_registry_ops(info), &plan, err)) != DR_OK)
        return s;
    gl_options o = gl_plan_options(&plan);
    pl_render_options po = {0};
    po.kept_mask = kept_mask;
    return pl_render(&plan, &o, &po, out, st, err);
}

#endif
