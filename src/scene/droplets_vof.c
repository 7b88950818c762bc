/* droplets_vof.c — the droplet source {"vof": PATH, ...}: droplets extracted
 * from a VoF field (an OpenFOAM case directory or a VTK file) by the rules of
 * docs/vof.md, read at load time. The reader gets what is left of the
 * scene's memory budget; the droplets are checked and reserved like every
 * other source's. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "dropref/dr_vof.h"
#include "scene_internal.h"

/* The time directory's name: a number, a string (a frame pattern
 * allowed), or {"start": T0, "step": DT}, which is T0 + frame·DT written with
 * 12 significant digits, so 0 + 3·0.1 finds the directory 0.3 (the reader
 * matches names by numeric value). *framed: the name depends on the frame. */
static dr_status vof_time(sc_ctx *ctx, const json_t *time, const sc_path *path, char *text,
                          size_t size, int *framed)
{
    static const char *const keys[] = {"start", "step", NULL};
    dr_status s;
    *framed = 0;
    if (json_is_number(time)) {
        snprintf(text, size, "%.17g", json_number_value(time));
        return DR_OK;
    }
    if (json_is_string(time)) {
        char *name = NULL;
        if ((s = sc_frame_text(ctx, path, json_string_value(time), &name, framed)))
            return s;
        snprintf(text, size, "%s", name);
        free(name);
        return DR_OK;
    }
    if (!json_is_object(time))
        return sc_fail(ctx, DR_ERR_INVALID, path,
                       "must be a number, a string or a time series {\"start\", \"step\"}");
    double start = 0.0, step = 0.0;
    sc_path pst = jr_key(path, "step");
    if ((s = jr_check_keys(&ctx->json, time, path, keys)) ||
        (s = jr_number_member(&ctx->json, time, path, "start", 1, &start, NULL)) ||
        (s = jr_number_member(&ctx->json, time, path, "step", 1, &step, NULL)) ||
        (s = jr_check_gt(&ctx->json, &pst, step, 0.0)) || (s = sc_frame_need(ctx, path)))
        return s;
    double t = start + (double)ctx->frame * step;
    if (!isfinite(t))
        return sc_fail(ctx, DR_ERR_INVALID, path, "the time of frame %lld is not finite",
                       (long long)ctx->frame);
    snprintf(text, size, "%.12g", t);
    *framed = 1;
    return DR_OK;
}

dr_status sc_droplets_vof(sc_ctx *ctx, const json_t *v, const sc_path *path, dr_droplet **out,
                          size_t *count)
{
    static const char *const keys[] = {"vof", "field", "threshold", "rule", "time",
                                       "max_cells", NULL};
    static const char *const rules[] = {"components", "paper", NULL};
    const char *rel = NULL, *field = NULL;
    const json_t *time = NULL;
    int rule = 0, has_threshold = 0;
    double threshold = DR_VOF_DEFAULT_THRESHOLD;
    long long max_cells = (long long)DR_VOF_DEFAULT_MAX_COMPONENT_CELLS;
    dr_status s;
    if ((s = jr_check_keys(&ctx->json, v, path, keys)) ||
        (s = jr_string_member(&ctx->json, v, path, "vof", 1, &rel)) ||
        (s = jr_string_member(&ctx->json, v, path, "field", 0, &field)) ||
        (s = jr_number_member(&ctx->json, v, path, "threshold", 0, &threshold, &has_threshold)) ||
        (s = jr_enum_member(&ctx->json, v, path, "rule", 0, rules, &rule)) ||
        (s = jr_int_member(&ctx->json, v, path, "max_cells", 0, 1, 2000000000, &max_cells, NULL)) ||
        (s = jr_member(&ctx->json, v, path, "time", 0, &time)))
        return s;
    if (rule < 0)
        rule = 0;
    if (has_threshold) {
        sc_path pt = jr_key(path, "threshold");
        if ((s = jr_check_range_open(&ctx->json, &pt, threshold, 0.0, 1.0)))
            return s;
    }
    if (rule == 1 && json_object_get(v, "max_cells")) {
        sc_path pm = jr_key(path, "max_cells");
        return sc_fail(ctx, DR_ERR_INVALID, &pm, "applies to \"rule\": \"components\" only");
    }
    /* "time": a number, a string naming the time directory (a frame
     * pattern allowed), or a time series {"start", "step"} (frames.c). */
    char time_text[64] = "";
    int framed = 0;
    if (time) {
        sc_path ptm = jr_key(path, "time");
        if ((s = vof_time(ctx, time, &ptm, time_text, sizeof time_text, &framed)))
            return s;
    }
    sc_path pv = jr_key(path, "vof");
    char *name = NULL;
    int pattern = 0;
    if ((s = sc_frame_text(ctx, &pv, rel, &name, &pattern)))
        return s;
    if (pattern || framed)
        pv = sc_path_frame(&pv, ctx->frame);
    size_t need = strlen(name) + (ctx->base_dir ? strlen(ctx->base_dir) : 0) + 2;
    char *full = malloc(need);
    if (!full) {
        free(name);
        return sc_fail(ctx, DR_ERR_NOMEM, &pv, "out of memory");
    }
    if (name[0] == '/' || !ctx->base_dir || !ctx->base_dir[0])
        snprintf(full, need, "%s", name);
    else
        snprintf(full, need, "%s/%s", ctx->base_dir, name);
    free(name);
    struct stat st;
    if (stat(full, &st) != 0) {
        s = sc_fail(ctx, DR_ERR_IO, &pv, "cannot open \"%s\": %s", full, strerror(errno));
        free(full);
        return s;
    }
    dr_vof_read_desc rd = {0};
    rd.field = field;
    rd.time = time ? time_text : NULL;
    size_t left = ctx->max_memory_bytes > ctx->memory_used ? ctx->max_memory_bytes - ctx->memory_used
                                                           : 1;
    rd.max_memory_bytes = left;
    dr_vof_field *vf = NULL;
    dr_error verr;
    dr_error_clear(&verr);
    if ((s = dr_vof_read(full, &rd, &vf, &verr))) {
        s = sc_fail(ctx, s, &pv, "%s", verr.message);
        free(full);
        return s;
    }
    free(full);
    dr_vof_extract_desc xd = {0};
    xd.rule = rule == 1 ? DR_VOF_RULE_PAPER : DR_VOF_RULE_COMPONENTS;
    xd.threshold = threshold;
    xd.max_cells = (size_t)max_cells;
    xd.max_droplets = ctx->max_droplets;
    xd.max_memory_bytes = left;
    dr_droplet *d = NULL;
    size_t n = 0;
    dr_vof_extract_stats stats;
    s = dr_vof_extract(vf, &xd, &d, &n, &stats, &verr);
    dr_vof_field_destroy(vf);
    if (s)
        return sc_fail(ctx, s, &pv, "%s", verr.message);
    if (n == 0) {
        free(d);
        return sc_fail(ctx, DR_ERR_INVALID, &pv,
                       "no droplets: %zu cells above the threshold %g form %zu components, %zu "
                       "of them bulk (more than %zu cells)", stats.cells_above, stats.threshold,
                       stats.components, stats.bulk_components, stats.max_cells);
    }
    /* The droplets are the scene's now: the same checks and reservation as
     * every other source. */
    dr_droplet *kept;
    if ((s = sc_alloc_droplets(ctx, path, n, &kept))) {
        free(d);
        return s;
    }
    memcpy(kept, d, n * sizeof *d);
    free(d);
    *out = kept;
    *count = n;
    return DR_OK;
}
