/* droplets_vof.c — the droplet source {"vof": PATH, ...}: droplets extracted
 * from a VoF field (an OpenFOAM case directory or a VTK file) by the rules of
 * docs/vof.md, read at load time. The reader gets what is left of the
 * scene's memory budget; the droplets are checked and reserved like every
 * other source's. */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "dropref/dr_vof.h"
#include "scene_internal.h"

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
    if ((s = sc_check_keys(ctx, v, path, keys)) ||
        (s = sc_string_member(ctx, v, path, "vof", 1, &rel)) ||
        (s = sc_string_member(ctx, v, path, "field", 0, &field)) ||
        (s = sc_number_member(ctx, v, path, "threshold", 0, &threshold, &has_threshold)) ||
        (s = sc_enum_member(ctx, v, path, "rule", 0, rules, &rule)) ||
        (s = sc_int_member(ctx, v, path, "max_cells", 0, 1, 2000000000, &max_cells, NULL)) ||
        (s = sc_member(ctx, v, path, "time", 0, &time)))
        return s;
    if (rule < 0)
        rule = 0;
    if (has_threshold) {
        sc_path pt = sc_path_key(path, "threshold");
        if ((s = sc_check_range_open(ctx, &pt, threshold, 0.0, 1.0)))
            return s;
    }
    if (rule == 1 && json_object_get(v, "max_cells")) {
        sc_path pm = sc_path_key(path, "max_cells");
        return sc_fail(ctx, DR_ERR_INVALID, &pm, "applies to \"rule\": \"components\" only");
    }
    /* "time": a number or a string naming the time directory. */
    char time_text[64] = "";
    if (time) {
        sc_path ptm = sc_path_key(path, "time");
        if (json_is_string(time))
            snprintf(time_text, sizeof time_text, "%s", json_string_value(time));
        else if (json_is_number(time))
            snprintf(time_text, sizeof time_text, "%.17g", json_number_value(time));
        else
            return sc_fail(ctx, DR_ERR_INVALID, &ptm, "must be a number or a string");
    }
    sc_path pv = sc_path_key(path, "vof");
    size_t need = strlen(rel) + (ctx->base_dir ? strlen(ctx->base_dir) : 0) + 2;
    char *full = malloc(need);
    if (!full)
        return sc_fail(ctx, DR_ERR_NOMEM, &pv, "out of memory");
    if (rel[0] == '/' || !ctx->base_dir || !ctx->base_dir[0])
        snprintf(full, need, "%s", rel);
    else
        snprintf(full, need, "%s/%s", ctx->base_dir, rel);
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
