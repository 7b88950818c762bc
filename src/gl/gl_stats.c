/* gl_stats.c — a GL render's figures (gl_options.h) as gl.* statistics
 * (docs/stats.md). */
#include "pipeline_internal.h"

dr_status gl_stats_export(const gl_stats *g, dr_stats *stats, dr_error *err)
{
    double draw[DR_GL_MAX_LAYERS], kept[DR_GL_MAX_LAYERS];
    int layers = g->layers < DR_GL_MAX_LAYERS ? g->layers : DR_GL_MAX_LAYERS;
    for (int k = 0; k < layers; k++) {
        draw[k] = g->draw_ms[k];
        kept[k] = (double)g->kept_after_cascade[k];
    }
    const struct {
        const char *key;
        double value;
    } numbers[] = {
        {"gl.passes", g->passes},
        {"gl.layers", g->layers},
        {"gl.shaded_layers", g->shaded_layers},
        {"gl.kept_after_cull", (double)g->kept_after_cull},
        {"gl.level_min", g->level_min},
        {"gl.level_max", g->level_max},
        {"gl.level_cap", g->level_cap},
        {"gl.bound_broken", (double)g->bound_broken},
        {"gl.setup_ms", g->setup_ms},
        {"gl.opaque_ms", g->opaque_ms},
        {"gl.cull_ms", g->cull_ms},
        {"gl.cascade_ms", g->cascade_ms},
        {"gl.draw_total_ms", g->draw_total_ms},
        {"gl.readback_ms", g->readback_ms},
        {"gl.composite_ms", g->composite_ms},
        {"gl.total_ms", g->total_ms},
        /* every pass after the context, programs and uploads */
        {"gl.frame_ms", g->total_ms - g->setup_ms},
    };
    dr_status st = dr_stats_set_text(stats, "gl.renderer", g->renderer, err);
    if (st == DR_OK)
        st = dr_stats_set_text(stats, "gl.version", g->version, err);
    if (st == DR_OK)
        st = dr_stats_set_text(stats, "gl.geometry", gl_geometry_name(g->geometry), err);
    for (size_t i = 0; st == DR_OK && i < sizeof numbers / sizeof numbers[0]; i++)
        st = dr_stats_set_number(stats, numbers[i].key, numbers[i].value, err);
    if (st == DR_OK)
        st = dr_stats_set_numbers(stats, "gl.draw_ms", draw, (size_t)layers, err);
    if (st == DR_OK)
        st = dr_stats_set_numbers(stats, "gl.kept_after_cascade", kept, (size_t)layers, err);
    return st;
}
