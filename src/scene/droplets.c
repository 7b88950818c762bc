/* droplets.c — the "droplets" section: an inline array, a file (CSV or
 * float32 records), the splash generator or a VoF field (droplets_vof.c).
 * Every source checks the count against the limits before it allocates
 * (droplet_alloc.c) and every droplet against the tracer's rule
 * (dr_geometry_limits.h), naming its place. */
#include "scene_internal.h"

#include "dropref/dr_geometry_limits.h"

#include <stdlib.h>
#include <string.h>

static dr_status parse_inline(sc_ctx *ctx, const json_t *v, const sc_path *path,
                              dr_droplet **out, size_t *count)
{
    size_t n = json_array_size(v);
    dr_droplet *d;
    dr_status s = sc_alloc_droplets(ctx, path, n, &d);
    if (s)
        return s;
    for (size_t i = 0; i < n; i++) {
        const json_t *e = json_array_get(v, i);
        sc_path pi = jr_index(path, i);
        if (!json_is_array(e) || json_array_size(e) != 4) {
            free(d);
            return sc_fail(ctx, DR_ERR_INVALID, &pi, "must be an array [x, y, z, r]");
        }
        double t[4];
        for (size_t k = 0; k < 4; k++) {
            sc_path pk = jr_index(&pi, k);
            if ((s = jr_number(&ctx->json, json_array_get(e, k), &pk, &t[k]))) {
                free(d);
                return s;
            }
        }
        d[i].center.x = t[0];
        d[i].center.y = t[1];
        d[i].center.z = t[2];
        d[i].radius = t[3];
        dr_droplet_part part = DR_DROPLET_RADIUS;
        dr_error why;
        if (dr_droplet_check(&d[i], &part, &why) != DR_OK) {
            free(d);
            sc_path pk = jr_index(&pi, (size_t)part);
            return sc_fail(ctx, why.status, &pk, "%s", why.message);
        }
    }
    *out = d;
    *count = n;
    return DR_OK;
}

static dr_status parse_file(sc_ctx *ctx, const json_t *v, const sc_path *path,
                            dr_droplet **out, size_t *count)
{
    static const char *const keys[] = {"file", "format", NULL};
    static const char *const formats[] = {"csv", "f32", NULL};
    dr_status s = jr_check_keys(&ctx->json, v, path, keys);
    const char *rel = NULL;
    int format = -1;
    if (s || (s = jr_string_member(&ctx->json, v, path, "file", 1, &rel)) ||
        (s = jr_enum_member(&ctx->json, v, path, "format", 0, formats, &format)))
        return s;
    sc_path pf = jr_key(path, "file");
    if (format < 0) {
        const char *dot = strrchr(rel, '.');
        if (dot && strcmp(dot, ".csv") == 0)
            format = 0;
        else
            return sc_fail(ctx, DR_ERR_INVALID, &pf,
                           "cannot tell the format of \"%s\": name it .csv or set "
                           "\"format\": \"csv\" or \"f32\"",
                           rel);
    }
    /* "drops.%04d.f32": one file per frame (docs/scene.md "Frames"); the
     * errors about that file name the frame. */
    char *name = NULL, *full = NULL;
    int pattern = 0;
    if ((s = sc_frame_text(ctx, &pf, rel, &name, &pattern)))
        return s;
    sc_path where = pattern ? sc_path_frame(&pf, ctx->frame) : pf;
    if ((s = sc_resolve_file(ctx, &where, name, &full))) {
        free(name);
        return s;
    }
    free(name);
    s = sc_droplets_file(ctx, &where, full,
                         format == 0 ? DR_DROPLET_FORMAT_CSV : DR_DROPLET_FORMAT_F32, out, count);
    free(full);
    return s;
}

dr_status sc_parse_droplets(sc_ctx *ctx, const json_t *v, const sc_path *path,
                            dr_droplet **out, size_t *count)
{
    *out = NULL;
    *count = 0;
    if (json_is_array(v))
        return parse_inline(ctx, v, path, out, count);
    if (json_is_object(v)) {
        if (json_object_get(v, "file"))
            return parse_file(ctx, v, path, out, count);
        if (json_object_get(v, "generator"))
            return sc_droplets_splash(ctx, v, path, out, count);
        if (json_object_get(v, "vof"))
            return sc_droplets_vof(ctx, v, path, out, count);
    }
    return sc_fail(ctx, DR_ERR_INVALID, path,
                   "must be an array of [x, y, z, r], {\"file\": ...}, {\"generator\": "
                   "\"splash\", ...} or {\"vof\": ...}");
}
