/* objects.c — the "objects" array: ground, box, tyre and imported meshes,
 * each turned into a dr_mesh with its albedo. */
#include "scene_internal.h"

#include "dropref/dr_geometry_limits.h"

#include <stdlib.h>
#include <string.h>

void sc_objects_free(dr_object *objects, size_t count)
{
    if (!objects)
        return;
    for (size_t i = 0; i < count; i++)
        sc_mesh_free(&objects[i].mesh);
    free(objects);
}

static dr_status parse_ground(sc_ctx *ctx, const json_t *v, const sc_path *path,
                              dr_object *o)
{
    static const char *const keys[] = {"type", "height", "extent", "albedo", NULL};
    dr_status s = jr_check_keys(&ctx->json, v, path, keys);
    double height = 0.0, extent = 100.0;
    if (!s)
        s = jr_number_member(&ctx->json, v, path, "height", 0, &height, NULL);
    if (!s)
        s = jr_number_member(&ctx->json, v, path, "extent", 0, &extent, NULL);
    if (s)
        return s;
    sc_path pe = jr_key(path, "extent");
    if ((s = jr_check_gt(&ctx->json, &pe, extent, 0.0)))
        return s;
    o->kind = DR_OBJECT_GROUND;
    return sc_mesh_ground(ctx, path, height, 0.0, 0.0, extent, &o->mesh);
}

static dr_status parse_box(sc_ctx *ctx, const json_t *v, const sc_path *path, dr_object *o)
{
    static const char *const keys[] = {"type", "min", "max", "center", "size", "albedo",
                                       NULL};
    dr_status s = jr_check_keys(&ctx->json, v, path, keys);
    if (s)
        return s;
    int by_corners = json_object_get(v, "min") || json_object_get(v, "max");
    int by_center = json_object_get(v, "center") || json_object_get(v, "size");
    if (by_corners == by_center)
        return sc_fail(ctx, DR_ERR_INVALID, path,
                       "give either \"min\" and \"max\" or \"center\" and \"size\"");
    dr_vec3 lo = {0, 0, 0}, hi = {0, 0, 0};
    if (by_corners) {
        if ((s = sc_vec3_member(ctx, v, path, "min", 1, &lo, NULL)) ||
            (s = sc_vec3_member(ctx, v, path, "max", 1, &hi, NULL)))
            return s;
        sc_path pmax = jr_key(path, "max");
        const double l[3] = {lo.x, lo.y, lo.z}, h[3] = {hi.x, hi.y, hi.z};
        for (size_t i = 0; i < 3; i++) {
            sc_path pi = jr_index(&pmax, i);
            if ((s = jr_check_gt(&ctx->json, &pi, h[i], l[i])))
                return s;
        }
    } else {
        dr_vec3 c = {0, 0, 0}, size = {0, 0, 0};
        if ((s = sc_vec3_member(ctx, v, path, "center", 1, &c, NULL)) ||
            (s = sc_vec3_member(ctx, v, path, "size", 1, &size, NULL)))
            return s;
        sc_path psize = jr_key(path, "size");
        const double t[3] = {size.x, size.y, size.z};
        for (size_t i = 0; i < 3; i++) {
            sc_path pi = jr_index(&psize, i);
            if ((s = jr_check_gt(&ctx->json, &pi, t[i], 0.0)))
                return s;
        }
        lo.x = c.x - 0.5 * size.x;
        lo.y = c.y - 0.5 * size.y;
        lo.z = c.z - 0.5 * size.z;
        hi.x = c.x + 0.5 * size.x;
        hi.y = c.y + 0.5 * size.y;
        hi.z = c.z + 0.5 * size.z;
    }
    o->kind = DR_OBJECT_BOX;
    return sc_mesh_box(ctx, path, lo, hi, &o->mesh);
}

static dr_status parse_segments(sc_ctx *ctx, const json_t *v, const sc_path *path,
                                uint32_t *major, uint32_t *minor)
{
    const json_t *seg = json_object_get(v, "segments");
    if (!seg)
        return DR_OK;
    sc_path p = jr_key(path, "segments");
    const long long lo = 3, hi = 1 << 16;
    if (json_is_integer(seg)) {
        long long n = (long long)json_integer_value(seg);
        if (n < lo || n > hi)
            return sc_fail(ctx, DR_ERR_INVALID, &p, "must be in [%lld, %lld] (got %lld)", lo,
                           hi, n);
        *major = (uint32_t)n;
        *minor = (uint32_t)(n / 3 > 3 ? n / 3 : 3);
        return DR_OK;
    }
    if (!json_is_array(seg) || json_array_size(seg) != 2)
        return sc_fail(ctx, DR_ERR_INVALID, &p,
                       "must be an integer or an array [major, minor] of 2 integers");
    uint32_t out[2];
    for (size_t i = 0; i < 2; i++) {
        const json_t *e = json_array_get(seg, i);
        sc_path pi = jr_index(&p, i);
        if (!json_is_integer(e))
            return sc_fail(ctx, DR_ERR_INVALID, &pi, "must be an integer");
        long long n = (long long)json_integer_value(e);
        if (n < lo || n > hi)
            return sc_fail(ctx, DR_ERR_INVALID, &pi, "must be in [%lld, %lld] (got %lld)", lo,
                           hi, n);
        out[i] = (uint32_t)n;
    }
    *major = out[0];
    *minor = out[1];
    return DR_OK;
}

static dr_status parse_tyre(sc_ctx *ctx, const json_t *v, const sc_path *path, dr_object *o)
{
    static const char *const keys[] = {"type", "center", "axis", "major_radius",
                                       "minor_radius", "segments", "albedo", NULL};
    dr_status s = jr_check_keys(&ctx->json, v, path, keys);
    dr_vec3 center = {0, 0, 0}, axis = {0, 0, 0};
    double major = 0.0, minor = 0.0;
    uint32_t nmajor = 96, nminor = 32;
    if (s || (s = sc_vec3_member(ctx, v, path, "center", 1, &center, NULL)) ||
        (s = sc_vec3_member(ctx, v, path, "axis", 1, &axis, NULL)) ||
        (s = jr_number_member(&ctx->json, v, path, "major_radius", 1, &major, NULL)) ||
        (s = jr_number_member(&ctx->json, v, path, "minor_radius", 1, &minor, NULL)) ||
        (s = parse_segments(ctx, v, path, &nmajor, &nminor)))
        return s;
    sc_path pa = jr_key(path, "axis"), pM = jr_key(path, "major_radius"),
            pm = jr_key(path, "minor_radius");
    /* minor < major keeps the torus free of self-intersection (a ring, not a
     * spindle), so its mesh is a closed two-manifold. */
    if ((s = sc_normalize(ctx, &pa, &axis)) || (s = jr_check_gt(&ctx->json, &pM, major, 0.0)) ||
        (s = jr_check_range_open(&ctx->json, &pm, minor, 0.0, major)))
        return s;
    o->kind = DR_OBJECT_TYRE;
    return sc_mesh_torus(ctx, path, center, axis, major, minor, nmajor, nminor, &o->mesh);
}

static dr_status parse_scale(sc_ctx *ctx, const json_t *v, const sc_path *path,
                             dr_vec3 *scale)
{
    const json_t *sv = json_object_get(v, "scale");
    if (!sv)
        return DR_OK;
    sc_path p = jr_key(path, "scale");
    dr_status s;
    if (json_is_number(sv)) {
        double k = 0.0;
        if ((s = jr_number(&ctx->json, sv, &p, &k)) || (s = jr_check_gt(&ctx->json, &p, k, 0.0)))
            return s;
        scale->x = scale->y = scale->z = k;
        return DR_OK;
    }
    if ((s = sc_vec3_member(ctx, v, path, "scale", 1, scale, NULL)))
        return s;
    const double t[3] = {scale->x, scale->y, scale->z};
    for (size_t i = 0; i < 3; i++) {
        sc_path pi = jr_index(&p, i);
        if ((s = jr_check_gt(&ctx->json, &pi, t[i], 0.0)))
            return s;
    }
    return DR_OK;
}

static dr_status parse_mesh(sc_ctx *ctx, const json_t *v, const sc_path *path, dr_object *o)
{
    static const char *const keys[] = {"type", "path", "albedo", "translate", "scale", NULL};
    dr_status s = jr_check_keys(&ctx->json, v, path, keys);
    const char *rel = NULL;
    dr_vec3 translate = {0, 0, 0}, scale = {1, 1, 1};
    if (s || (s = jr_string_member(&ctx->json, v, path, "path", 1, &rel)) ||
        (s = sc_vec3_member(ctx, v, path, "translate", 0, &translate, NULL)) ||
        (s = parse_scale(ctx, v, path, &scale)))
        return s;
    sc_path pp = jr_key(path, "path");
    char *full = NULL;
    if ((s = sc_resolve_file(ctx, &pp, rel, &full)))
        return s;
    o->kind = DR_OBJECT_MESH;
    s = sc_mesh_import(ctx, &pp, full, scale, translate, &o->mesh);
    free(full);
    return s;
}

/* The tracer's rule (dr_geometry_limits.h) on every vertex, here, where the
 * message can name the object: a box of size 1e300 has float vertices at
 * infinity, which the tracer would refuse only at render time. */
static dr_status check_vertices(sc_ctx *ctx, const sc_path *path, const dr_mesh *m)
{
    for (size_t i = 0; i < m->vertex_count; i++) {
        dr_error why;
        if (dr_vertex_check(&m->positions[3 * i], &why) != DR_OK)
            return sc_fail(ctx, DR_ERR_INVALID, path, "vertex %zu: %s", i, why.message);
    }
    return DR_OK;
}

static dr_status parse_object(sc_ctx *ctx, const json_t *v, const sc_path *path,
                              dr_object *o)
{
    static const char *const types[] = {"ground", "box", "tyre", "mesh", NULL};
    dr_status s = jr_expect_object(&ctx->json, v, path);
    int type = 0;
    dr_rgb albedo = {0, 0, 0};
    if (s || (s = jr_enum_member(&ctx->json, v, path, "type", 1, types, &type)) ||
        (s = sc_rgb_member(ctx, v, path, "albedo", 1, &albedo, NULL)))
        return s;
    sc_path pal = jr_key(path, "albedo");
    if ((s = sc_check_rgb_unit(ctx, &pal, albedo)))
        return s;
    switch (type) {
    case 0: s = parse_ground(ctx, v, path, o); break;
    case 1: s = parse_box(ctx, v, path, o); break;
    case 2: s = parse_tyre(ctx, v, path, o); break;
    default: s = parse_mesh(ctx, v, path, o); break;
    }
    o->mesh.albedo = albedo;
    return s ? s : check_vertices(ctx, path, &o->mesh);
}

dr_status sc_parse_objects(sc_ctx *ctx, const json_t *v, const sc_path *path,
                           dr_object **out, size_t *count)
{
    *out = NULL;
    *count = 0;
    if (!v)
        return DR_OK;
    if (!json_is_array(v))
        return sc_fail(ctx, DR_ERR_INVALID, path, "must be an array of objects");
    size_t n = json_array_size(v);
    if (n == 0)
        return DR_OK;
    dr_object *objects = calloc(n, sizeof *objects);
    if (!objects)
        return sc_fail(ctx, DR_ERR_NOMEM, path, "out of memory");
    for (size_t i = 0; i < n; i++) {
        sc_path pi = jr_index(path, i);
        dr_status s = parse_object(ctx, json_array_get(v, i), &pi, &objects[i]);
        if (s) {
            sc_objects_free(objects, n);
            return s;
        }
    }
    *out = objects;
    *count = n;
    return DR_OK;
}
