/* parse_settings.c — the small sections of a scene: camera, liquid, light,
 * effects and render settings. Defaults are those of docs/scene.md. */
#include "scene_internal.h"

#include "dropref/dr_geometry_limits.h"

#include <string.h>

dr_status sc_parse_camera(sc_ctx *ctx, const json_t *v, const sc_path *path,
                          uint32_t layers, dr_camera *out)
{
    static const char *const keys[] = {"type", "position", "look_at", "up", "fov_y_degrees",
                                       "ortho_height", "near", "far", "width", "height",
                                       NULL};
    static const char *const types[] = {"perspective", "orthographic", NULL};
    dr_status s = jr_expect_object(&ctx->json, v, path);
    if (!s)
        s = jr_check_keys(&ctx->json, v, path, keys);
    if (s)
        return s;
    dr_camera c;
    memset(&c, 0, sizeof c);
    c.up.y = 1.0;
    c.near_plane = 0.01;
    c.far_plane = 1000.0;
    int type = 0;
    long long w = 0, h = 0;
    if ((s = jr_enum_member(&ctx->json, v, path, "type", 1, types, &type)) ||
        (s = sc_vec3_member(ctx, v, path, "position", 1, &c.position, NULL)) ||
        (s = sc_vec3_member(ctx, v, path, "look_at", 1, &c.look_at, NULL)) ||
        (s = sc_vec3_member(ctx, v, path, "up", 0, &c.up, NULL)) ||
        (s = jr_number_member(&ctx->json, v, path, "near", 0, &c.near_plane, NULL)) ||
        (s = jr_number_member(&ctx->json, v, path, "far", 0, &c.far_plane, NULL)) ||
        (s = jr_int_member(&ctx->json, v, path, "width", 1, 1, 65536, &w, NULL)) ||
        (s = jr_int_member(&ctx->json, v, path, "height", 1, 1, 65536, &h, NULL)))
        return s;
    c.type = type == 0 ? DR_CAMERA_PERSPECTIVE : DR_CAMERA_ORTHOGRAPHIC;
    c.width = (uint32_t)w;
    c.height = (uint32_t)h;

    /* Only the key of the chosen projection is allowed: a stray one would be
     * silently ignored otherwise. */
    const char *own = type == 0 ? "fov_y_degrees" : "ortho_height";
    const char *other = type == 0 ? "ortho_height" : "fov_y_degrees";
    if (json_object_get(v, other)) {
        sc_path p = jr_key(path, other);
        return sc_fail(ctx, DR_ERR_INVALID, &p, "not allowed for a %s camera", types[type]);
    }
    double value = 0.0;
    if ((s = jr_number_member(&ctx->json, v, path, own, 1, &value, NULL)))
        return s;
    sc_path pown = jr_key(path, own);
    if (type == 0) {
        if ((s = jr_check_range_open(&ctx->json, &pown, value, 0.0, 180.0)))
            return s;
        c.fov_y_degrees = value;
    } else {
        if ((s = jr_check_gt(&ctx->json, &pown, value, 0.0)))
            return s;
        c.ortho_height = value;
    }
    sc_path pn = jr_key(path, "near"), pf = jr_key(path, "far"),
            pp = jr_key(path, "position"), pt = jr_key(path, "look_at");
    /* The eye and the planes stay within the tracer's coordinates; far is
     * also the depth layer's background value, a float. */
    if ((s = sc_check_coordinates(ctx, &pp, c.position)) ||
        (s = sc_check_coordinates(ctx, &pt, c.look_at)) ||
        (s = jr_check_gt(&ctx->json, &pn, c.near_plane, 0.0)) ||
        (s = jr_check_gt(&ctx->json, &pf, c.far_plane, c.near_plane)) ||
        (s = jr_check_range(&ctx->json, &pf, c.far_plane, 0.0, DR_COORDINATE_MAX)))
        return s;
    if (type != 0 && (s = jr_check_range(&ctx->json, &pown, value, 0.0, DR_COORDINATE_MAX)))
        return s;

    uint64_t fragments = (uint64_t)c.width * (uint64_t)c.height * (uint64_t)layers;
    if (fragments > ctx->max_pixel_layers)
        return sc_fail(ctx, DR_ERR_NOMEM, path,
                       "width * height * render.layers = %u * %u * %u = %llu exceeds the "
                       "limit of %llu (dr_scene_load_desc.max_pixel_layers)",
                       c.width, c.height, layers, (unsigned long long)fragments,
                       (unsigned long long)ctx->max_pixel_layers);

    dr_error cam_err;
    if (dr_camera_validate(&c, &cam_err) != DR_OK) {
        const char *why = cam_err.message;
        if (strncmp(why, "camera: ", 8) == 0) /* the path already says so */
            why += 8;
        return sc_fail(ctx, DR_ERR_INVALID, path, "%s", why);
    }
    *out = c;
    return DR_OK;
}

dr_status sc_parse_liquid(sc_ctx *ctx, const json_t *v, const sc_path *path, dr_liquid *out)
{
    static const char *const keys[] = {"n", "absorption", "diffuse", "roughness",
                                       "specular_weight", NULL};
    dr_status s = jr_expect_object(&ctx->json, v, path);
    if (!s)
        s = jr_check_keys(&ctx->json, v, path, keys);
    if (s)
        return s;
    dr_liquid l;
    memset(&l, 0, sizeof l);
    l.roughness = 0.1;
    l.specular_weight = 1.0;
    if ((s = jr_number_member(&ctx->json, v, path, "n", 1, &l.n, NULL)) ||
        (s = sc_rgb_member(ctx, v, path, "absorption", 0, &l.absorption, NULL)) ||
        (s = sc_rgb_member(ctx, v, path, "diffuse", 0, &l.diffuse, NULL)) ||
        (s = jr_number_member(&ctx->json, v, path, "roughness", 0, &l.roughness, NULL)) ||
        (s = jr_number_member(&ctx->json, v, path, "specular_weight", 0, &l.specular_weight, NULL)))
        return s;
    sc_path pn = jr_key(path, "n"), pa = jr_key(path, "absorption"),
            pd = jr_key(path, "diffuse"), pr = jr_key(path, "roughness"),
            ps = jr_key(path, "specular_weight");
    /* The bounds keep every output finite (DR_RADIANCE_MAX says how): no
     * optical material comes near n = 100, a slope below 1e-3 is a mirror
     * whose lobe no sample can resolve (and m^2 underflows long before
     * 1e-200), and a weight above 100 is no longer a Cook-Torrance weight. */
    if ((s = jr_check_range(&ctx->json, &pn, l.n, 1.0, 100.0)) ||
        (s = sc_check_rgb_ge0(ctx, &pa, l.absorption)) ||
        (s = sc_check_rgb_unit(ctx, &pd, l.diffuse)) ||
        (s = jr_check_range(&ctx->json, &pr, l.roughness, 1e-3, 100.0)) ||
        (s = jr_check_range(&ctx->json, &ps, l.specular_weight, 0.0, 100.0)))
        return s;
    *out = l;
    return DR_OK;
}

dr_status sc_parse_light(sc_ctx *ctx, const json_t *v, const sc_path *path, dr_light *out)
{
    static const char *const keys[] = {"direction", "intensity", "angular_radius_degrees", NULL};
    dr_status s = jr_expect_object(&ctx->json, v, path);
    if (!s)
        s = jr_check_keys(&ctx->json, v, path, keys);
    if (s)
        return s;
    dr_light l;
    memset(&l, 0, sizeof l);
    l.angular_radius_degrees = DR_SUN_ANGULAR_RADIUS_DEGREES;
    if ((s = sc_vec3_member(ctx, v, path, "direction", 1, &l.direction, NULL)) ||
        (s = sc_rgb_member(ctx, v, path, "intensity", 1, &l.intensity, NULL)) ||
        (s = jr_number_member(&ctx->json, v, path, "angular_radius_degrees", 0,
                              &l.angular_radius_degrees, NULL)))
        return s;
    sc_path pd = jr_key(path, "direction"), pi = jr_key(path, "intensity"),
            pa = jr_key(path, "angular_radius_degrees");
    if ((s = sc_normalize(ctx, &pd, &l.direction)) ||
        (s = sc_check_rgb_radiance(ctx, &pi, l.intensity)) ||
        (s = jr_check_ge(&ctx->json, &pa, l.angular_radius_degrees, 0.0)) ||
        (s = jr_check_range_open(&ctx->json, &pa, l.angular_radius_degrees, -1.0, 90.0)))
        return s;
    *out = l;
    return DR_OK;
}

/* The scene keys of the effects, in the order of the dr_effect bits. */
static const char *const effect_keys[DR_EFFECT_COUNT + 1] = {
#define EFFECT_KEY(NAME, key, bit) [bit] = #key,
    DR_EFFECT_TABLE(EFFECT_KEY)
#undef EFFECT_KEY
    [DR_EFFECT_COUNT] = NULL};

const char *dr_effect_name(unsigned bit)
{
    return bit < sizeof effect_keys / sizeof effect_keys[0] - 1 ? effect_keys[bit] : NULL;
}

void dr_effects_describe(uint32_t effects, char *buf, size_t size)
{
    size_t len = 0;
    if (size == 0)
        return;
    buf[0] = '\0';
    for (unsigned b = 0; effect_keys[b]; b++) {
        if (!(effects & (1u << b)))
            continue;
        int n = snprintf(buf + len, size - len, "%s%s", len ? "," : "", effect_keys[b]);
        if (n < 0 || (size_t)n >= size - len)
            return; /* cut, never overflowed */
        len += (size_t)n;
    }
    if (len == 0)
        snprintf(buf, size, "none");
}

dr_status sc_parse_effects(sc_ctx *ctx, const json_t *v, const sc_path *path, uint32_t *out)
{
    const char *const *keys = effect_keys;
    uint32_t mask = DR_EFFECT_ALL;
    if (!v) {
        *out = mask;
        return DR_OK;
    }
    dr_status s = jr_expect_object(&ctx->json, v, path);
    if (!s)
        s = jr_check_keys(&ctx->json, v, path, keys);
    if (s)
        return s;
    for (uint32_t i = 0; keys[i]; i++) {
        int on = 1;
        if ((s = jr_bool_member(&ctx->json, v, path, keys[i], &on)))
            return s;
        if (!on)
            mask &= ~(1u << i);
    }
    *out = mask;
    return DR_OK;
}

dr_status sc_parse_render(sc_ctx *ctx, const json_t *v, const sc_path *path,
                          dr_render_settings *out)
{
    static const char *const keys[] = {"spp", "seed", "layers", "lod_dp", "silhouette",
                                       "hemisphere_pole", "gl_geometry", NULL};
    static const char *const silhouettes[] = {"exact", "hemisphere", NULL};
    static const char *const poles[] = {"eye", "view_axis", NULL};
    static const char *const geometries[] = {"tessellation", "impostor", NULL};
    dr_render_settings r;
    memset(&r, 0, sizeof r);
    r.spp = 4;
    r.layers = 4;
    r.lod_dp = 0.5;
    r.silhouette = DR_SCENE_SILHOUETTE_EXACT;
    r.hemisphere_pole = DR_SCENE_POLE_EYE;
    r.gl_geometry = DR_SCENE_GL_TESSELLATION;
    if (!v) {
        *out = r;
        return DR_OK;
    }
    dr_status s = jr_expect_object(&ctx->json, v, path);
    if (!s)
        s = jr_check_keys(&ctx->json, v, path, keys);
    if (s)
        return s;
    long long spp = r.spp, layers = r.layers;
    int sil = 0, pole = 0, geometry = 0;
    if ((s = jr_int_member(&ctx->json, v, path, "spp", 0, 1, 1 << 20, &spp, NULL)) ||
        (s = jr_u64_member(&ctx->json, v, path, "seed", &r.seed)) ||
        (s = jr_int_member(&ctx->json, v, path, "layers", 0, 1, 256, &layers, NULL)) ||
        (s = jr_number_member(&ctx->json, v, path, "lod_dp", 0, &r.lod_dp, NULL)) ||
        (s = jr_enum_member(&ctx->json, v, path, "silhouette", 0, silhouettes, &sil)) ||
        (s = jr_enum_member(&ctx->json, v, path, "hemisphere_pole", 0, poles, &pole)) ||
        (s = jr_enum_member(&ctx->json, v, path, "gl_geometry", 0, geometries, &geometry)))
        return s;
    /* Below 1/1000 pixel the error bound is finer than any rasterizer's
     * sub-pixel grid and only drives every droplet to the tessellation cap
     * (slowly: 1e-300 kept Mesa busy for minutes); above 1000 pixels every
     * droplet is a triangle fan of the lowest level. */
    sc_path pl = jr_key(path, "lod_dp");
    if ((s = jr_check_range(&ctx->json, &pl, r.lod_dp, 1e-3, 1e3)))
        return s;
    r.spp = (uint32_t)spp;
    r.layers = (uint32_t)layers;
    r.silhouette = sil ? DR_SCENE_SILHOUETTE_HEMISPHERE : DR_SCENE_SILHOUETTE_EXACT;
    r.hemisphere_pole = pole ? DR_SCENE_POLE_VIEW_AXIS : DR_SCENE_POLE_EYE;
    r.gl_geometry = geometry ? DR_SCENE_GL_IMPOSTOR : DR_SCENE_GL_TESSELLATION;
    *out = r;
    return DR_OK;
}
