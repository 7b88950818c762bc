/* scene_values.c — the scene's own kinds of values on top of the JSON
 * reader (json_reader.h): points and directions, colours, radiances, and
 * the domains the renderer needs of them. */
#include "scene_internal.h"

#include "dropref/dr_geometry_limits.h"

#include <math.h>

dr_status sc_vec3_member(sc_ctx *ctx, const json_t *obj, const sc_path *path,
                         const char *key, int required, dr_vec3 *out, int *present)
{
    double t[3] = {out->x, out->y, out->z};
    dr_status s = jr_numbers_member(&ctx->json, obj, path, key, required, 3, t, present);
    if (s == DR_OK) {
        out->x = t[0];
        out->y = t[1];
        out->z = t[2];
    }
    return s;
}

dr_status sc_rgb_member(sc_ctx *ctx, const json_t *obj, const sc_path *path,
                        const char *key, int required, dr_rgb *out, int *present)
{
    double t[3] = {out->r, out->g, out->b};
    dr_status s = jr_numbers_member(&ctx->json, obj, path, key, required, 3, t, present);
    if (s == DR_OK) {
        out->r = t[0];
        out->g = t[1];
        out->b = t[2];
    }
    return s;
}

/* Each of the three values of path in [lo, hi]; the first outside is named. */
static dr_status check_each(sc_ctx *ctx, const sc_path *path, const double t[3], double lo,
                            double hi)
{
    for (size_t i = 0; i < 3; i++) {
        sc_path p = jr_index(path, i);
        dr_status s = jr_check_range(&ctx->json, &p, t[i], lo, hi);
        if (s)
            return s;
    }
    return DR_OK;
}

dr_status sc_check_rgb_radiance(sc_ctx *ctx, const sc_path *path, dr_rgb c)
{
    const double t[3] = {c.r, c.g, c.b};
    return check_each(ctx, path, t, 0.0, DR_RADIANCE_MAX);
}

dr_status sc_check_coordinates(sc_ctx *ctx, const sc_path *path, dr_vec3 v)
{
    const double t[3] = {v.x, v.y, v.z};
    return check_each(ctx, path, t, -DR_COORDINATE_MAX, DR_COORDINATE_MAX);
}

dr_status sc_check_rgb_unit(sc_ctx *ctx, const sc_path *path, dr_rgb c)
{
    const double t[3] = {c.r, c.g, c.b};
    return check_each(ctx, path, t, 0.0, 1.0);
}

dr_status sc_check_rgb_ge0(sc_ctx *ctx, const sc_path *path, dr_rgb c)
{
    const double t[3] = {c.r, c.g, c.b};
    for (size_t i = 0; i < 3; i++) {
        sc_path p = jr_index(path, i);
        dr_status s = jr_check_ge(&ctx->json, &p, t[i], 0.0);
        if (s)
            return s;
    }
    return DR_OK;
}

dr_status sc_normalize(sc_ctx *ctx, const sc_path *path, dr_vec3 *v)
{
    double len = sqrt(v->x * v->x + v->y * v->y + v->z * v->z);
    if (!(len > 0.0) || !isfinite(len))
        return sc_fail(ctx, DR_ERR_INVALID, path, "must be a non-zero finite vector");
    v->x /= len;
    v->y /= len;
    v->z /= len;
    return DR_OK;
}
