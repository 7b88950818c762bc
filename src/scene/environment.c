/* environment.c — the "environment" section (image paths are resolved and
 * checked here; the images themselves are read by the io layer) and the
 * procedural sky's radiance. */
#include "scene_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static const char *const face_keys[DR_CUBE_FACE_COUNT] = {"px", "nx", "py", "ny", "pz", "nz"};

const char *dr_cube_face_key(int face)
{
    return face >= 0 && face < DR_CUBE_FACE_COUNT ? face_keys[face] : NULL;
}

void sc_environment_free(dr_environment *env)
{
    for (int i = 0; i < DR_CUBE_FACE_COUNT; i++) {
        free((void *)(uintptr_t)env->faces[i]);
        env->faces[i] = NULL;
    }
    free((void *)(uintptr_t)env->path);
    env->path = NULL;
}

static dr_status parse_sun(sc_ctx *ctx, const json_t *v, const sc_path *path, dr_sky *sky)
{
    static const char *const keys[] = {"direction", "angular_radius_degrees", "radiance",
                                       NULL};
    dr_status s = jr_expect_object(&ctx->json, v, path);
    if (!s)
        s = jr_check_keys(&ctx->json, v, path, keys);
    if (s)
        return s;
    sky->has_sun = 1;
    sky->sun_angular_radius_degrees = 0.265; /* the real sun */
    if ((s = sc_vec3_member(ctx, v, path, "direction", 1, &sky->sun_direction, NULL)) ||
        (s = jr_number_member(&ctx->json, v, path, "angular_radius_degrees", 0,
                              &sky->sun_angular_radius_degrees, NULL)) ||
        (s = sc_rgb_member(ctx, v, path, "radiance", 1, &sky->sun_radiance, NULL)))
        return s;
    sc_path pd = jr_key(path, "direction"),
            pa = jr_key(path, "angular_radius_degrees"),
            pr = jr_key(path, "radiance");
    if ((s = sc_normalize(ctx, &pd, &sky->sun_direction)) ||
        (s = jr_check_range_open(&ctx->json, &pa, sky->sun_angular_radius_degrees, 0.0, 90.0)) ||
        (s = sc_check_rgb_radiance(ctx, &pr, sky->sun_radiance)))
        return s;
    return DR_OK;
}

static dr_status parse_sky(sc_ctx *ctx, const json_t *v, const sc_path *path, dr_sky *sky)
{
    dr_status s;
    if ((s = sc_rgb_member(ctx, v, path, "zenith", 1, &sky->zenith, NULL)) ||
        (s = sc_rgb_member(ctx, v, path, "horizon", 1, &sky->horizon, NULL)) ||
        (s = sc_rgb_member(ctx, v, path, "ground", 1, &sky->ground, NULL)))
        return s;
    sc_path pz = jr_key(path, "zenith"), ph = jr_key(path, "horizon"),
            pg = jr_key(path, "ground");
    if ((s = sc_check_rgb_radiance(ctx, &pz, sky->zenith)) ||
        (s = sc_check_rgb_radiance(ctx, &ph, sky->horizon)) ||
        (s = sc_check_rgb_radiance(ctx, &pg, sky->ground)))
        return s;
    const json_t *sun = json_object_get(v, "sun");
    if (sun) {
        sc_path ps = jr_key(path, "sun");
        return parse_sun(ctx, sun, &ps, sky);
    }
    return DR_OK;
}

static dr_status parse_faces(sc_ctx *ctx, const json_t *v, const sc_path *path,
                             dr_environment *env)
{
    const json_t *faces;
    dr_status s = jr_member(&ctx->json, v, path, "faces", 1, &faces);
    if (s)
        return s;
    sc_path pf = jr_key(path, "faces");
    static const char *const keys[] = {"px", "nx", "py", "ny", "pz", "nz", NULL};
    if ((s = jr_expect_object(&ctx->json, faces, &pf)) ||
        (s = jr_check_keys(&ctx->json, faces, &pf, keys)))
        return s;
    for (int i = 0; i < DR_CUBE_FACE_COUNT; i++) {
        const char *rel = NULL;
        if ((s = jr_string_member(&ctx->json, faces, &pf, face_keys[i], 1, &rel)))
            return s;
        sc_path pi = jr_key(&pf, face_keys[i]);
        char *full = NULL;
        if ((s = sc_resolve_file(ctx, &pi, rel, &full)))
            return s;
        env->faces[i] = full;
    }
    return DR_OK;
}

dr_status sc_parse_environment(sc_ctx *ctx, const json_t *v, const sc_path *path,
                               dr_environment *out)
{
    static const char *const types[] = {"constant", "cubemap", "latlong", "sky", NULL};
    static const char *const keys_constant[] = {"type", "color", NULL};
    static const char *const keys_cubemap[] = {"type", "faces", NULL};
    static const char *const keys_latlong[] = {"type", "path", NULL};
    static const char *const keys_sky[] = {"type", "zenith", "horizon", "ground", "sun", NULL};
    static const char *const *const keys_of[] = {keys_constant, keys_cubemap, keys_latlong,
                                                 keys_sky};
    memset(out, 0, sizeof *out);
    dr_status s = jr_expect_object(&ctx->json, v, path);
    int type = 0;
    if (!s)
        s = jr_enum_member(&ctx->json, v, path, "type", 1, types, &type);
    if (!s)
        s = jr_check_keys(&ctx->json, v, path, keys_of[type]);
    if (s)
        return s;
    out->type = (dr_environment_type)type;
    switch (out->type) {
    case DR_ENVIRONMENT_CONSTANT: {
        if ((s = sc_rgb_member(ctx, v, path, "color", 1, &out->color, NULL)))
            return s;
        sc_path pc = jr_key(path, "color");
        return sc_check_rgb_radiance(ctx, &pc, out->color);
    }
    case DR_ENVIRONMENT_CUBEMAP:
        s = parse_faces(ctx, v, path, out);
        break;
    case DR_ENVIRONMENT_LATLONG: {
        const char *rel = NULL;
        if ((s = jr_string_member(&ctx->json, v, path, "path", 1, &rel)))
            return s;
        sc_path pp = jr_key(path, "path");
        char *full = NULL;
        s = sc_resolve_file(ctx, &pp, rel, &full);
        out->path = full;
        break;
    }
    case DR_ENVIRONMENT_SKY:
        return parse_sky(ctx, v, path, &out->sky);
    }
    if (s)
        sc_environment_free(out);
    return s;
}
