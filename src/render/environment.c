/* environment.c — docs/model.md §10: constant, cubemap, lat-long and sky
 * environments, sampled as the GL path samples them. */
#include "render_env.h"
#include "environment_check.h"

#include <math.h>
#include <string.h>

dr_status render_env_init(render_env *env, const dr_environment *desc, size_t max_bytes,
                          dr_error *err)
{
    memset(env, 0, sizeof *env);
    env->type = desc->type;
    env->color = desc->color;
    env->sky = desc->sky;
    /* Errors name the scene key of the image (the caller adds the scene). */
    if (desc->type == DR_ENVIRONMENT_LATLONG) {
        dr_status st = dr_image_read_linear_bounded(desc->path, max_bytes, &env->latlong, err);
        if (st == DR_OK)
            st = render_env_check_image(desc->path, &env->latlong, NULL, err);
        if (st != DR_OK) {
            render_env_release(env);
            dr_error_prefix(err, "$.environment.path");
        }
        return st;
    }
    if (desc->type == DR_ENVIRONMENT_CUBEMAP) {
        for (int f = 0; f < DR_CUBE_FACE_COUNT; f++) {
            dr_status st = dr_image_read_linear_bounded(desc->faces[f], max_bytes, &env->faces[f],
                                                        err);
            if (st == DR_OK)
                st = render_env_check_image(desc->faces[f], &env->faces[f], &env->faces[0], err);
            if (st != DR_OK) {
                render_env_release(env);
                dr_error_prefix(err, "$.environment.faces.%s", dr_cube_face_key(f));
                return st;
            }
        }
    }
    return DR_OK;
}

void render_env_release(render_env *env)
{
    for (int f = 0; f < DR_CUBE_FACE_COUNT; f++)
        dr_float_image_free(&env->faces[f]);
    dr_float_image_free(&env->latlong);
}

static dr_rgb texel(const dr_float_image *img, int x, int y)
{
    const float *p = img->rgb + 3 * ((size_t)y * (size_t)img->width + (size_t)x);
    dr_rgb c = {p[0], p[1], p[2]};
    return c;
}

/* Bilinear lookup at texture coordinates (s, t) ∈ [0,1]², t = 0 the top row,
 * texel centres at (i + ½)/size as in GL. wrap_s: repeat in s, else clamp. */
static dr_rgb bilinear(const dr_float_image *img, double s, double t, int wrap_s)
{
    double x = s * img->width - 0.5, y = t * img->height - 0.5;
    double fx = floor(x), fy = floor(y);
    double ax = x - fx, ay = y - fy;
    int x0 = (int)fx, y0 = (int)fy, x1 = x0 + 1, y1 = y0 + 1;
    if (wrap_s) {
        x0 = ((x0 % img->width) + img->width) % img->width;
        x1 = ((x1 % img->width) + img->width) % img->width;
    } else {
        x0 = x0 < 0 ? 0 : (x0 >= img->width ? img->width - 1 : x0);
        x1 = x1 < 0 ? 0 : (x1 >= img->width ? img->width - 1 : x1);
    }
    y0 = y0 < 0 ? 0 : (y0 >= img->height ? img->height - 1 : y0);
    y1 = y1 < 0 ? 0 : (y1 >= img->height ? img->height - 1 : y1);
    dr_rgb c00 = texel(img, x0, y0), c10 = texel(img, x1, y0);
    dr_rgb c01 = texel(img, x0, y1), c11 = texel(img, x1, y1);
    dr_rgb c;
    c.r = (c00.r * (1 - ax) + c10.r * ax) * (1 - ay) + (c01.r * (1 - ax) + c11.r * ax) * ay;
    c.g = (c00.g * (1 - ax) + c10.g * ax) * (1 - ay) + (c01.g * (1 - ax) + c11.g * ax) * ay;
    c.b = (c00.b * (1 - ax) + c10.b * ax) * (1 - ay) + (c01.b * (1 - ax) + c11.b * ax) * ay;
    return c;
}

/* OpenGL 4.5 §8.13 table 8.19: the major axis picks the face; (sc, tc, ma). */
static dr_rgb cubemap(const render_env *env, dr_vec3 d)
{
    double ax = fabs(d.x), ay = fabs(d.y), az = fabs(d.z);
    int face;
    double sc, tc, ma;
    if (ax >= ay && ax >= az) {
        face = d.x >= 0 ? DR_CUBE_PX : DR_CUBE_NX;
        sc = d.x >= 0 ? -d.z : d.z;
        tc = -d.y;
        ma = ax;
    } else if (ay >= az) {
        face = d.y >= 0 ? DR_CUBE_PY : DR_CUBE_NY;
        sc = d.x;
        tc = d.y >= 0 ? d.z : -d.z;
        ma = ay;
    } else {
        face = d.z >= 0 ? DR_CUBE_PZ : DR_CUBE_NZ;
        sc = d.z >= 0 ? d.x : -d.x;
        tc = -d.y;
        ma = az;
    }
    /* GL's t grows with the texture's row index as uploaded (row 0 first);
     * faces are uploaded top row first, so t = 0 is the image's top row. */
    return bilinear(&env->faces[face], 0.5 * (sc / ma + 1.0), 0.5 * (tc / ma + 1.0), 0);
}

static dr_rgb latlong(const render_env *env, dr_vec3 d)
{
    double y = d.y > 1.0 ? 1.0 : (d.y < -1.0 ? -1.0 : d.y);
    double u = 0.5 + atan2(d.x, -d.z) / (2.0 * DR_PI);
    double v = acos(y) / DR_PI;
    return bilinear(&env->latlong, u, v, 1);
}

dr_rgb dr_sky_radiance(const dr_sky *sky, dr_vec3 d)
{
    dr_rgb c;
    if (d.y >= 0.0) {
        double t = sqrt(d.y > 1.0 ? 1.0 : d.y);
        c.r = sky->horizon.r + (sky->zenith.r - sky->horizon.r) * t;
        c.g = sky->horizon.g + (sky->zenith.g - sky->horizon.g) * t;
        c.b = sky->horizon.b + (sky->zenith.b - sky->horizon.b) * t;
    } else {
        c = sky->ground;
    }
    if (sky->has_sun) {
        double cos_sun = d.x * sky->sun_direction.x + d.y * sky->sun_direction.y +
                         d.z * sky->sun_direction.z;
        if (cos_sun >= cos(sky->sun_angular_radius_degrees * DR_PI / 180.0)) {
            c.r += sky->sun_radiance.r;
            c.g += sky->sun_radiance.g;
            c.b += sky->sun_radiance.b;
        }
    }
    return c;
}

dr_rgb dr_environment_lookup(const render_env *env, dr_vec3 d)
{
    switch (env->type) {
    case DR_ENVIRONMENT_CONSTANT: return env->color;
    case DR_ENVIRONMENT_CUBEMAP: return cubemap(env, d);
    case DR_ENVIRONMENT_LATLONG: return latlong(env, d);
    case DR_ENVIRONMENT_SKY: return dr_sky_radiance(&env->sky, d);
    }
    return env->color; /* defensive: the scene layer validated the type */
}
