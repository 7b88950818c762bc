/* test_gl_pipeline_functions.c — the GLSL of the pipeline's named formulas
 * (docs/model.md §3–§12: camera ray, sphere front hit, droplet LOD level,
 * sphere screen bound, sky radiance, environment lookup, opaque shading,
 * droplet layer), run in a
 * compute shader (tests/gl/pipeline_harness.comp) on dense sweeps of inputs,
 * against the C function of the same name.
 *
 * The inputs are rounded to float first and the C side is evaluated in
 * double on exactly those values, so a difference is the float port's own.
 * Where a formula is sensitive to its inputs (the terminator, TIR, the
 * caustic), each value is held to its float rounding plus the allowance:
 * how far the C result moves when the inputs move by a few float ulps.
 * Every quantity prints its largest difference, where it occurs, and the
 * bound it is held to.
 */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dropref/dr_camera.h"
#include "dropref/dr_optics.h"
#include "droplet_layer.h"
#include "gl_harness.h"
#include "gl_shader.h"
#include "gl_shader_sources.h"
#include "gl_test_util.h"
#include "harness.h"
#include "opaque_shading.h"
#include "render_env.h"
#include "sphere.h"

#ifndef DROPREF_GL_TEST_DIR
#define DROPREF_GL_TEST_DIR "."
#endif

/* float's machine epsilon, in double. */
#define FEPS ((double)FLT_EPSILON)

enum {
    FN_CAMERA_RAY = 0, FN_SPHERE_FRONT, FN_DROPLET_LOD, FN_ENVIRONMENT, FN_OPAQUE, FN_DROPLET_LAYER,
    FN_SCREEN_BOUND
};

/* The scene every harness run shares: a liquid, a light, a sky and the two
 * cameras. */
static const dr_liquid liquid = {1.33, {0.6, 0.2, 0.08}, {0.1, 0.12, 0.15}, 0.25, 0.9};

static dr_light test_light(void)
{
    dr_light l;
    l.direction = unit(-0.3, -0.8, -0.5);
    l.intensity = (dr_rgb){2.5, 2.4, 2.2};
    return l;
}

static dr_sky test_sky(void)
{
    dr_sky s;
    memset(&s, 0, sizeof s);
    s.zenith = (dr_rgb){0.15, 0.3, 0.8};
    s.horizon = (dr_rgb){0.8, 0.85, 0.9};
    s.ground = (dr_rgb){0.25, 0.22, 0.2};
    s.has_sun = 1;
    s.sun_direction = unit(0.3, 0.8, 0.5);
    s.sun_angular_radius_degrees = 5.0;
    s.sun_radiance = (dr_rgb){40.0, 38.0, 35.0};
    return s;
}

static dr_camera test_camera(int ortho)
{
    dr_camera c;
    memset(&c, 0, sizeof c);
    c.type = ortho ? DR_CAMERA_ORTHOGRAPHIC : DR_CAMERA_PERSPECTIVE;
    c.position = (dr_vec3){0.3, 1.2, 4.5};
    c.look_at = (dr_vec3){0.0, 0.4, 0.0};
    c.up = (dr_vec3){0.0, 1.0, 0.0};
    c.fov_y_degrees = 45.0;
    c.ortho_height = 3.0;
    c.near_plane = 0.1;
    c.far_plane = 50.0;
    c.width = 640;
    c.height = 480;
    return c;
}

/* The single-precision values the pipeline's uniforms hold. */
static dr_vec3 fl3(dr_vec3 v)
{
    dr_vec3 r = {fl(v.x), fl(v.y), fl(v.z)};
    return r;
}

static void set3(GLuint p, const char *name, dr_vec3 v)
{
    glUniform3f(glGetUniformLocation(p, name), fl(v.x), fl(v.y), fl(v.z));
}

static void set_rgb3(GLuint p, const char *name, dr_rgb v)
{
    glUniform3f(glGetUniformLocation(p, name), fl(v.r), fl(v.g), fl(v.b));
}

/* The uniforms of pipeline.glsl, environment.glsl and droplet_layer.glsl, as
 * src/gl/pipeline_uniforms.c sets them. */
static void set_scene_uniforms(GLuint p, const dr_camera *cam, double lod_dp, int lod_cap)
{
    double view[16], proj[16];
    dr_camera_view_matrix(cam, view);
    dr_camera_projection_matrix(cam, proj);
    glUseProgram(p);
    glUniform2f(glGetUniformLocation(p, "u_viewport"), (float)cam->width, (float)cam->height);
    glUniform2f(glGetUniformLocation(p, "u_sample_offset"), 0.5f, 0.5f);
    set3(p, "u_eye", cam->position);
    set3(p, "u_cam_side", (dr_vec3){view[0], view[4], view[8]});
    set3(p, "u_cam_up", (dr_vec3){view[1], view[5], view[9]});
    set3(p, "u_cam_forward", dr_camera_forward(cam));
    glUniform2f(glGetUniformLocation(p, "u_proj_scale"), fl(proj[0]), fl(proj[5]));
    glUniform1f(glGetUniformLocation(p, "u_near"), fl(cam->near_plane));
    glUniform1f(glGetUniformLocation(p, "u_far"), fl(cam->far_plane));
    dr_light l = test_light();
    set3(p, "u_light_dir", l.direction);
    set_rgb3(p, "u_light_rgb", l.intensity);
    glUniform1f(glGetUniformLocation(p, "u_n"), fl(liquid.n));
    set_rgb3(p, "u_absorption", liquid.absorption);
    set_rgb3(p, "u_diffuse", liquid.diffuse);
    glUniform1f(glGetUniformLocation(p, "u_roughness"), fl(liquid.roughness));
    glUniform1f(glGetUniformLocation(p, "u_specular_weight"), fl(liquid.specular_weight));
    glUniform1i(glGetUniformLocation(p, "u_entry_iterations"), DR_ENTRY_EXACT);
    glUniform1f(glGetUniformLocation(p, "u_lod_dp"), fl(lod_dp));
    glUniform1i(glGetUniformLocation(p, "u_lod_cap"), lod_cap);
    dr_sky s = test_sky();
    set_rgb3(p, "u_env_color", (dr_rgb){0.4, 0.5, 0.6});
    set_rgb3(p, "u_sky_zenith", s.zenith);
    set_rgb3(p, "u_sky_horizon", s.horizon);
    set_rgb3(p, "u_sky_ground", s.ground);
    glUniform1i(glGetUniformLocation(p, "u_sky_has_sun"), 1);
    set3(p, "u_sky_sun_direction", s.sun_direction);
    glUniform1f(glGetUniformLocation(p, "u_sky_sun_cos"),
                fl(cos(s.sun_angular_radius_degrees * DR_PI / 180.0)));
    set_rgb3(p, "u_sky_sun_radiance", s.sun_radiance);
}

/* The C side's camera, environment and light with every value rounded to
 * the float the uniform holds, so that the comparison measures the GLSL. */
static dr_camera float_camera(const dr_camera *c)
{
    dr_camera r = *c;
    r.position = fl3(c->position);
    return r;
}

static render_env float_env(int sky)
{
    render_env e;
    memset(&e, 0, sizeof e);
    e.type = sky ? DR_ENVIRONMENT_SKY : DR_ENVIRONMENT_CONSTANT;
    e.color = (dr_rgb){fl(0.4), fl(0.5), fl(0.6)};
    e.sky = test_sky();
    e.sky.sun_direction = fl3(e.sky.sun_direction);
    return e;
}

static GLuint build_harness(const char *text, int ortho, int sky)
{
    static const char *const libraries[] = {"tables.glsl", "common.glsl", "optics.glsl",
                                            "pipeline.glsl", "environment.glsl",
                                            "opaque_shading.glsl", "droplet_layer.glsl"};
    gl_stage_source stage = {0};
    stage.stage = GL_COMPUTE_SHADER;
    stage.name = "pipeline_harness.comp";
    for (size_t k = 0; k < sizeof libraries / sizeof libraries[0]; k++) {
        stage.parts[k].name = libraries[k];
        stage.parts[k].text = gl_shader_source_find(libraries[k]);
    }
    stage.parts[7].name = "pipeline_harness.comp";
    stage.parts[7].text = text;
    stage.part_count = 8;
    const char *defines[16];
    int n = 0;
#define EFFECT_ON(NAME, key, bit) defines[n++] = "DR_EFFECT_" #NAME;
    DR_EFFECT_TABLE(EFFECT_ON)
#undef EFFECT_ON
    if (ortho)
        defines[n++] = "PL_CAMERA_ORTHO";
    defines[n++] = sky ? "PL_ENV=3" : "PL_ENV=0";
    GLuint program = 0;
    dr_error err = {0};
    th_check(gl_program_build(&stage, 1, defines, n, &program, &err) == DR_OK,
             "building the pipeline harness (ortho %d, sky %d): %s", ortho, sky, err.message);
    return program;
}

/* ---- camera ray and sphere front hit -------------------------------------- */

static void test_camera_ray(GLuint program, const dr_camera *cam, const char *label)
{
    batch b = {0};
    for (int y = 0; y <= 48; y++)
        for (int x = 0; x <= 64; x++) {
            float *r = batch_add(&b);
            r[0] = fl(cam->width * x / 64.0 + 0.5 * (y % 2));
            r[1] = fl(cam->height * y / 48.0);
        }
    set_scene_uniforms(program, cam, 0.5, 64);
    if (!th_check(run_batch(program, FN_CAMERA_RAY, &b), "camera ray harness run"))
        return;
    dr_camera fc = float_camera(cam);
    STAT(so, "camera ray origin");
    STAT(sd, "camera ray direction");
    double scale = fabs(fc.position.x) + fabs(fc.position.y) + fabs(fc.position.z) + fc.near_plane +
                   fc.ortho_height;
    for (int i = 0; i < b.count; i++) {
        const float *in = rec_in(&b, i), *out = rec_out(&b, i);
        dr_vec3 o, d;
        dr_camera_ray(&fc, in[0], in[1], &o, &d);
        check_vec(&so, out, o, "origin", i);
        check_vec(&sd, out + 3, d, "direction", i);
    }
    printf("camera ray (%s), %d image points:\n", label, b.count);
    /* The view basis and the projection's diagonal are float uniforms: a few
     * float ulps of the camera's extent. */
    stat_report(&so, 16.0 * FEPS * scale, 0.0);
    stat_report(&sd, 16.0 * FEPS, 0.0);
    batch_free(&b);
}

static void test_sphere_front(GLuint program)
{
    batch b = {0};
    th_rng rng = th_rng_seeded(7);
    for (int i = 0; i < 20000; i++) {
        float *r = batch_add(&b);
        double radius = pow(10.0, -3.0 + 5.0 * th_uniform(&rng));
        double dist = radius * pow(10.0, 0.01 + 3.0 * th_uniform(&rng));
        dr_vec3 c = {th_uniform(&rng) - 0.5, th_uniform(&rng) - 0.5, th_uniform(&rng) - 0.5};
        dr_vec3 to = random_unit(&rng);
        dr_vec3 o = {c.x + dist * to.x, c.y + dist * to.y, c.z + dist * to.z};
        /* Aim near the sphere: a closest approach within 1.2 radii. */
        dr_vec3 a, e;
        perpendiculars(to, &a, &e);
        double off = 1.2 * radius * th_uniform(&rng), ang = 2.0 * DR_PI * th_uniform(&rng);
        dr_vec3 aim = {c.x + off * (cos(ang) * a.x + sin(ang) * e.x) - o.x,
                       c.y + off * (cos(ang) * a.y + sin(ang) * e.y) - o.y,
                       c.z + off * (cos(ang) * a.z + sin(ang) * e.z) - o.z};
        dr_vec3 d = unit(aim.x, aim.y, aim.z);
        dr_vec3 of = put_vec(r, o), df = put_vec(r + 3, d), cf = put_vec(r + 6, c);
        (void)of, (void)df, (void)cf;
        r[9] = fl(radius);
    }
    if (!th_check(run_batch(program, FN_SPHERE_FRONT, &b), "sphere front hit harness run"))
        return;
    STAT(st, "sphere front t / radius (off the rim)");
    long met_mismatch = 0, rim = 0;
    for (int i = 0; i < b.count; i++) {
        const float *in = rec_in(&b, i), *out = rec_out(&b, i);
        dr_vec3 o = vec_of(in), d = vec_of(in + 3), c = vec_of(in + 6);
        double radius = in[9], t = 0.0;
        int met = dr_sphere_front_t(o, d, c, radius, &t);
        /* How close the line passes to the rim, in radii: within float
         * rounding of the discriminant the two may disagree. */
        dr_vec3 f = {o.x - c.x, o.y - c.y, o.z - c.z};
        double bb = f.x * d.x + f.y * d.y + f.z * d.z;
        dr_vec3 v = {f.x - bb * d.x, f.y - bb * d.y, f.z - bb * d.z};
        double miss = fabs(sqrt(v.x * v.x + v.y * v.y + v.z * v.z) / radius - 1.0);
        double flen = sqrt(f.x * f.x + f.y * f.y + f.z * f.z);
        double band = 64.0 * FEPS * (1.0 + flen / radius);
        if ((out[0] != 0.0f) != (met != 0)) {
            if (miss <= band)
                rim++;
            else
                met_mismatch++;
            continue;
        }
        if (met && miss > sqrt(band))
            stat_check(&st, (double)out[1] / radius, t / radius, 0, "record %d (|f|/r = %.3g)", i,
                       flen / radius);
    }
    printf("sphere front hit, %d rays at radii 1e-3..1e2, distances 1..1e3 radii: %ld differ "
           "within the rim band\n",
           b.count, rim);
    th_measure_le("sphere front hit: met/missed mismatches off the rim band", (double)met_mismatch, 0.0);
    stat_report(&st, 0.0, 64.0 * FEPS);
    batch_free(&b);
}

/* ---- droplet LOD level ------------------------------------------------------ */

static int near_level_boundary(double alpha, int level)
{
    double lo = dr_lod_ring_max_sector(level), hi = dr_lod_ring_max_sector(level - 1);
    return fabs(alpha - lo) <= 1e-5 * alpha || (level > 1 && fabs(alpha - hi) <= 1e-5 * alpha);
}

/* How far the oracle's alpha moves when the shader's float inputs to it
 * move by two ulps: the centre distance |C − E| (its three differences and
 * the length: 2 ulps of |C| + |E| each way) and the radius. Near the eye
 * the tangent length sqrt((|C − E| − R)(|C − E| + R)) cancels, and this is
 * large; elsewhere it is a few ulps of alpha. */
static double lod_allowance(const dr_camera *fc, const dr_droplet *d, double dp, int cap,
                            double alpha)
{
    dr_vec3 e = {d->center.x - fc->position.x, d->center.y - fc->position.y,
                 d->center.z - fc->position.z};
    double dist = sqrt(e.x * e.x + e.y * e.y + e.z * e.z);
    double move = 2.0 * FEPS *
                  (fabs(d->center.x) + fabs(d->center.y) + fabs(d->center.z) +
                   fabs(fc->position.x) + fabs(fc->position.y) + fabs(fc->position.z));
    double worst = 0.0;
    for (int sd = -1; sd <= 1; sd += 2)
        for (int sr = -1; sr <= 1; sr += 2) {
            double k = 1.0 + sd * move / dist;
            dr_droplet m = {{fc->position.x + k * e.x, fc->position.y + k * e.y,
                             fc->position.z + k * e.z},
                            d->radius * (1.0 + sr * 2.0 * FEPS)};
            dr_lod lod;
            if (dr_droplet_lod(fc, &m, dp, cap, &lod, NULL) != DR_OK)
                return (double)INFINITY; /* the eye is within the rounding of the surface */
            worst = fmax(worst, fabs(lod.alpha - alpha));
        }
    return worst;
}

static void test_droplet_lod(GLuint program, const dr_camera *cam, const char *label)
{
    batch b = {0};
    th_rng rng = th_rng_seeded(11);
    for (int i = 0; i < 8000; i++) {
        float *r = batch_add(&b);
        dr_vec3 c = {8.0 * th_uniform(&rng) - 4.0, 4.0 * th_uniform(&rng) - 1.0,
                     20.0 * th_uniform(&rng) - 16.0};
        put_vec(r, c);
        r[3] = fl(pow(10.0, -4.0 + 4.5 * th_uniform(&rng)));
    }
    static const int cap = 64;
    static const double dp = 0.5;
    set_scene_uniforms(program, cam, dp, cap);
    if (!th_check(run_batch(program, FN_DROPLET_LOD, &b), "droplet LOD harness run"))
        return;
    dr_camera fc = float_camera(cam);
    STAT(al, "droplet LOD alpha");
    long discrete = 0, band = 0, eye_inside = 0;
    int ortho = cam->type == DR_CAMERA_ORTHOGRAPHIC;
    for (int i = 0; i < b.count; i++) {
        const float *in = rec_in(&b, i), *out = rec_out(&b, i);
        dr_droplet d = {vec_of(in), in[3]};
        dr_lod lod;
        dr_vec3 e = {d.center.x - fc.position.x, d.center.y - fc.position.y, d.center.z - fc.position.z};
        int inside = !ortho && sqrt(e.x * e.x + e.y * e.y + e.z * e.z) <= d.radius;
        dr_status st = dr_droplet_lod(&fc, &d, dp, cap, &lod, NULL);
        if (inside) {
            /* No outline: C refuses, the culling pass drops the droplet. */
            th_check(st == DR_ERR_INVALID, "dr_droplet_lod accepted record %d (eye inside)", i);
            eye_inside++;
            continue;
        }
        if (!th_check(st == DR_OK, "dr_droplet_lod rejected record %d", i))
            continue;
        /* The sensitivity to the inputs' rounding, plus the float
         * evaluation of the sector formula itself (4 asin(sqrt(q/2)) and
         * the projection's scale: a few ulps of alpha). */
        double allow = lod_allowance(&fc, &d, dp, cap, lod.alpha) + 8.0 * FEPS * lod.alpha;
        stat_check_allow(&al, out[0], lod.alpha, allow, "record %d (R %.3g)", i, d.radius);
        int same = (out[1] != 0.0f) == (lod.below_tolerance != 0) && (int)out[2] == lod.sectors &&
                   (int)out[3] == lod.edge_level && (int)out[4] == lod.level &&
                   (out[5] != 0.0f) == (lod.bound_holds != 0);
        if (!same) {
            double x = 2.0 * DR_PI / lod.alpha;
            if (near_level_boundary(lod.alpha, lod.edge_level) || fabs(x - round(x)) <= 2e-5 * x ||
                lod.below_tolerance)
                band++;
            else
                discrete++;
        }
    }
    printf("droplet LOD level (%s), %d droplets, dp %.2g, cap %d: %ld differ at a level "
           "boundary, %ld hold the eye (no outline)\n",
           label, b.count, dp, cap, band, eye_inside);
    /* Every alpha within its allowance; the relative error is printed for
     * the reader (it is largest where the eye nears a droplet). */
    stat_report_allow(&al, 0.0);
    printf("  %s: max rel %.3g at %s\n", al.name, al.max_rel, al.at_rel[0] ? al.at_rel : "-");
    th_measure_le("droplet LOD: level/sector/tolerance mismatches off a boundary", (double)discrete,
                  0.0);
    batch_free(&b);
}


/* ---- sphere screen bound ----------------------------------------------------- */

/* The C bound of (centre, radius) as the values the harness returns: the
 * axis, then rho_min, rho_max, tau over the rectangle's reach |rho_min| +
 * |rho_max| + tau (float rounds those coordinates relative to their
 * magnitude, whatever the rectangle's size; near the eye plane they are
 * huge). */
static int c_bound(const dr_camera *cam, dr_vec3 c, double radius, double v[5], double *reach)
{
    dr_screen_bound b;
    dr_sphere_screen_bound(cam, c, radius, &b);
    if (!b.bounded)
        return 0;
    double r = fabs(b.rho_min) + fabs(b.rho_max) + b.tau;
    if (reach)
        *reach = r;
    else
        r = 1.0; /* the caller scales */
    v[0] = b.axis[0];
    v[1] = b.axis[1];
    v[2] = b.rho_min / r;
    v[3] = b.rho_max / r;
    v[4] = b.tau / r;
    return 1;
}

static void test_screen_bound(GLuint program, const dr_camera *cam, const char *label)
{
    batch b = {0};
    th_rng rng = th_rng_seeded(29);
    dr_camera fc = float_camera(cam);
    dr_vec3 fwd = dr_camera_forward(cam);
    for (int i = 0; i < 6000; i++) {
        float *r = batch_add(&b);
        /* Centres up to 70° off the view axis at 0.1 … 100 units, R/d up to
         * 0.98 (orthographic: anywhere in front). */
        dr_vec3 dir = random_unit(&rng);
        double along = dir.x * fwd.x + dir.y * fwd.y + dir.z * fwd.z;
        if (along < 0.35)
            dir = (dr_vec3){dir.x + (0.35 - along + 0.5) * fwd.x, dir.y + (0.35 - along + 0.5) * fwd.y,
                            dir.z + (0.35 - along + 0.5) * fwd.z};
        dir = unit(dir.x, dir.y, dir.z);
        double d = pow(10.0, -1.0 + 3.0 * th_uniform(&rng));
        dr_vec3 c = {cam->position.x + d * dir.x, cam->position.y + d * dir.y, cam->position.z + d * dir.z};
        put_vec(r, c);
        r[3] = fl(d * 0.98 * pow(th_uniform(&rng), 2.0) + 1e-6);
    }
    set_scene_uniforms(program, cam, 0.5, 64);
    if (!th_check(run_batch(program, FN_SCREEN_BOUND, &b), "sphere screen bound harness run"))
        return;
    STAT(sb, "sphere screen bound (axis; rho, tau / reach)");
    long flag_mismatch = 0, edge = 0, unbounded = 0;
    th_rng jitter = th_rng_seeded(31);
    for (int i = 0; i < b.count; i++) {
        const float *in = rec_in(&b, i), *out = rec_out(&b, i);
        dr_vec3 c = vec_of(in);
        double radius = in[3], want[5], reach = 1.0;
        int bounded = c_bound(&fc, c, radius, want, &reach);
        dr_vec3 rel = {c.x - fc.position.x, c.y - fc.position.y, c.z - fc.position.z};
        double dist = sqrt(rel.x * rel.x + rel.y * rel.y + rel.z * rel.z);
        double z = rel.x * fwd.x + rel.y * fwd.y + rel.z * fwd.z;
        if ((out[0] != 0.0f) != bounded) {
            /* Float decides z > R within a few ulps of the distance. */
            if (fabs(z - radius) <= 16.0 * FEPS * (dist + radius))
                edge++;
            else
                flag_mismatch++;
            continue;
        }
        if (!bounded) {
            unbounded++;
            continue;
        }
        /* The allowance: how far the C bound moves when the centre and the
         * radius move by a few float ulps of the eye distance. */
        double allow[5] = {0};
        for (int k = 0; k < 4; k++) {
            double e = 4.0 * FEPS * (dist + fabs(fc.position.x) + fabs(fc.position.y) + fabs(fc.position.z));
            dr_vec3 m = {c.x + e * (2.0 * th_uniform(&jitter) - 1.0), c.y + e * (2.0 * th_uniform(&jitter) - 1.0),
                         c.z + e * (2.0 * th_uniform(&jitter) - 1.0)};
            double moved[5];
            if (!c_bound(&fc, m, radius * (1.0 + 4.0 * FEPS * (2.0 * th_uniform(&jitter) - 1.0)), moved,
                         NULL)) {
                for (int q = 0; q < 5; q++)
                    allow[q] = INFINITY;
                break;
            }
            for (int q = 0; q < 5; q++)
                allow[q] = fmax(allow[q], fabs((q < 2 ? moved[q] : moved[q] / reach) - want[q]));
        }
        double got[5] = {out[1], out[2], dbl(out[3]) / reach, dbl(out[4]) / reach, dbl(out[5]) / reach};
        for (int q = 0; q < 5; q++)
            stat_check_allow(&sb, got[q], want[q], 2.0 * allow[q], "record %d value %d (R/d %.3g)", i, q,
                             radius / dist);
    }
    printf("sphere screen bound (%s), %d spheres: %ld unbounded (reaching the eye plane), %ld decided by "
           "float at z = R\n",
           label, b.count, unbounded, edge);
    th_measure_le("sphere screen bound: bounded/unbounded mismatches off z = R", (double)flag_mismatch, 0.0);
    /* Float: a few ulps of the coordinates beyond the input sensitivity. */
    stat_report_allow(&sb, 64.0 * FEPS);
    batch_free(&b);
}

/* ---- environment, opaque shading, droplet layer ------------------------------- */

static void test_environment(GLuint program, int sky)
{
    batch b = {0};
    th_rng rng = th_rng_seeded(13);
    for (int i = 0; i < 20000; i++)
        put_vec(batch_add(&b), random_unit(&rng));
    dr_camera cam = test_camera(0);
    set_scene_uniforms(program, &cam, 0.5, 64);
    if (!th_check(run_batch(program, FN_ENVIRONMENT, &b), "environment harness run"))
        return;
    render_env env = float_env(sky);
    STAT(ss, "sky radiance");
    STAT(se, sky ? "environment lookup (sky)" : "environment lookup (constant)");
    long sun_edge = 0;
    double cos_sun = cos(env.sky.sun_angular_radius_degrees * DR_PI / 180.0);
    for (int i = 0; i < b.count; i++) {
        const float *in = rec_in(&b, i), *out = rec_out(&b, i);
        dr_vec3 d = vec_of(in);
        double c = d.x * env.sky.sun_direction.x + d.y * env.sky.sun_direction.y +
                   d.z * env.sky.sun_direction.z;
        if (fabs(c - cos_sun) <= 4.0 * FEPS) {
            sun_edge++; /* the disc's edge: float decides */
            continue;
        }
        dr_rgb s = dr_sky_radiance(&env.sky, d), e = dr_environment_lookup(&env, d);
        for (int k = 0; k < 3; k++) {
            double sv[3] = {s.r, s.g, s.b}, ev[3] = {e.r, e.g, e.b};
            stat_check(&ss, out[k], sv[k], 0, "record %d channel %d", i, k);
            stat_check(&se, out[3 + k], ev[k], 0, "record %d channel %d", i, k);
        }
    }
    printf("environment (%s), %d directions (%ld on the sun disc's edge skipped):\n",
           sky ? "sky" : "constant", b.count, sun_edge);
    stat_report(&ss, 0.0, 8.0 * FEPS);
    stat_report(&se, 0.0, 8.0 * FEPS);
    batch_free(&b);
}

static void test_opaque(GLuint program)
{
    batch b = {0};
    th_rng rng = th_rng_seeded(17);
    for (int i = 0; i < 20000; i++) {
        float *r = batch_add(&b);
        r[0] = fl(th_uniform(&rng));
        r[1] = fl(th_uniform(&rng));
        r[2] = fl(th_uniform(&rng));
        put_vec(r + 3, random_unit(&rng));
        put_vec(r + 6, random_unit(&rng));
    }
    dr_camera cam = test_camera(0);
    set_scene_uniforms(program, &cam, 0.5, 64);
    if (!th_check(run_batch(program, FN_OPAQUE, &b), "opaque shading harness run"))
        return;
    render_env env = float_env(1);
    dr_light l = test_light();
    l.direction = fl3(l.direction);
    STAT(so, "opaque shading");
    for (int i = 0; i < b.count; i++) {
        const float *in = rec_in(&b, i), *out = rec_out(&b, i);
        dr_rgb albedo = {in[0], in[1], in[2]};
        dr_vec3 n = vec_of(in + 3), d = vec_of(in + 6);
        /* The sun disc's edge and the facing flip at n·d = 0 are decided by
         * float rounding; keep away from both. */
        double nd = n.x * d.x + n.y * d.y + n.z * d.z;
        if (fabs(nd) <= 8.0 * FEPS)
            continue;
        dr_vec3 nf = nd > 0.0 ? (dr_vec3){-n.x, -n.y, -n.z} : n;
        double c = nf.x * env.sky.sun_direction.x + nf.y * env.sky.sun_direction.y +
                   nf.z * env.sky.sun_direction.z;
        if (fabs(c - cos(env.sky.sun_angular_radius_degrees * DR_PI / 180.0)) <= 8.0 * FEPS)
            continue;
        dr_rgb want = dr_opaque_shade(&l, &env, albedo, n, d);
        double w[3] = {want.r, want.g, want.b};
        for (int k = 0; k < 3; k++)
            stat_check(&so, out[k], w[k], 0, "record %d channel %d", i, k);
    }
    printf("opaque shading, %d surface points:\n", b.count);
    stat_report(&so, 0.0, 8.0 * FEPS);
    batch_free(&b);
}

/* The C droplet layer at (radius, normal, dir), all terms and τ flattened. */
static void c_layer(const droplet_model *m, double radius, dr_vec3 n, dr_vec3 d, double out[21])
{
    droplet_shading sh;
    dr_droplet_layer(m, radius, n, d, &sh);
    for (int q = 0; q < DR_TERM_BACKGROUND; q++) {
        out[3 * q] = sh.term[q].r;
        out[3 * q + 1] = sh.term[q].g;
        out[3 * q + 2] = sh.term[q].b;
    }
    out[18] = sh.transmittance.r;
    out[19] = sh.transmittance.g;
    out[20] = sh.transmittance.b;
}

static dr_vec3 nudge(dr_vec3 v, th_rng *rng, double size)
{
    dr_vec3 r = {v.x + size * (2.0 * th_uniform(rng) - 1.0), v.y + size * (2.0 * th_uniform(rng) - 1.0),
                 v.z + size * (2.0 * th_uniform(rng) - 1.0)};
    return unit(r.x, r.y, r.z);
}

static void test_droplet_layer(GLuint program)
{
    batch b = {0};
    th_rng rng = th_rng_seeded(19);
    for (int i = 0; i < 12000; i++) {
        float *r = batch_add(&b);
        r[0] = fl(pow(10.0, -3.0 + 4.0 * th_uniform(&rng)));
        dr_vec3 d = random_unit(&rng), n = random_unit(&rng);
        double nd = n.x * d.x + n.y * d.y + n.z * d.z;
        if (nd > 0.0) /* a front hit: the normal faces the ray */
            n = (dr_vec3){-n.x, -n.y, -n.z};
        put_vec(r + 1, n);
        put_vec(r + 4, d);
    }
    dr_camera cam = test_camera(0);
    set_scene_uniforms(program, &cam, 0.5, 64);
    if (!th_check(run_batch(program, FN_DROPLET_LAYER, &b), "droplet layer harness run"))
        return;
    render_env env = float_env(1);
    droplet_model m;
    memset(&m, 0, sizeof m);
    dr_liquid lq = liquid;
    m.liquid = &lq;
    m.light_dir = fl3(test_light().direction);
    m.light_rgb = test_light().intensity;
    m.effects = DR_EFFECT_ALL;
    m.entry_iterations = DR_ENTRY_EXACT;
    m.env = &env;
    STAT(sl, "droplet layer terms and tau");
    long refracted_values = 0;
    th_rng jitter = th_rng_seeded(23);
    for (int i = 0; i < b.count; i++) {
        const float *in = rec_in(&b, i), *out = rec_out(&b, i);
        double radius = in[0];
        dr_vec3 n = vec_of(in + 1), d = vec_of(in + 4);
        double want[21];
        c_layer(&m, radius, n, d, want);
        /* The allowance: how far the C layer moves when the normal and the
         * direction move by a few float ulps (the terminator, the caustic,
         * TIR, the sun disc's edge move it by much more than float
         * rounding). */
        double allow[21] = {0};
        for (int k = 0; k < 4; k++) {
            double moved[21];
            c_layer(&m, radius, nudge(n, &jitter, 8.0 * FEPS), nudge(d, &jitter, 8.0 * FEPS),
                    moved);
            for (int q = 0; q < 21; q++)
                allow[q] = fmax(allow[q], fabs(moved[q] - want[q]));
        }
        /* Refracted light (docs/model.md §6): the entry solve finds t = sin β
         * to float rounding, but near grazing entry φ = asin(n t) — and the
         * path's Fresnel weight and direction with it — is conditioned like
         * sqrt(ε) (dt/dφ = cos φ / n → 0): a term lit through the liquid
         * carries that relative error in float. */
        dr_vec3 L = m.light_dir;
        dr_view_chord chord = dr_view_refract(liquid.n, d, n);
        int front_refracted = L.x * n.x + L.y * n.y + L.z * n.z >= 0.0;
        int back_refracted = L.x * chord.exit_normal.x + L.y * chord.exit_normal.y +
                                 L.z * chord.exit_normal.z >= 0.0;
        for (int q = 0; q < 21; q++) {
            int term = q / 3;
            int refracted = (term <= DR_TERM_FRONT_SPECULAR && front_refracted) ||
                            ((term == DR_TERM_BACK_DIFFUSE || term == DR_TERM_BACK_SPECULAR) &&
                             back_refracted);
            double conditioning = refracted ? 16.0 * sqrt(FEPS) * fabs(want[q]) : 0.0;
            refracted_values += refracted;
            stat_check_allow(&sl, out[q], want[q],
                             2.0 * allow[q] + conditioning + 1e-5 * (fabs(want[q]) + 1e-3),
                             "record %d value %d (R %.3g%s)", i, q, radius,
                             refracted ? ", refracted light" : "");
        }
    }
    printf("droplet layer (n %.2f, all effects, sky), %d front hits, %ld values lit through the "
           "liquid (allowance 16 sqrt(eps) relative):\n",
           liquid.n, b.count, refracted_values);
    stat_report_allow(&sl, 1e-4);
    batch_free(&b);
}

int main(void)
{
    gl_context *ctx = gtu_context_or_skip("gl_pipeline_functions", 4, 3, 0);
    char *harness = gtu_read_text(DROPREF_GL_TEST_DIR "/pipeline_harness.comp");
    if (!th_check(harness != NULL, "the harness shader could not be read")) {
        gl_context_destroy(ctx);
        return th_finish("gl_pipeline_functions");
    }
    GLuint persp_sky = build_harness(harness, 0, 1), ortho_sky = build_harness(harness, 1, 1);
    GLuint persp_const = build_harness(harness, 0, 0);
    if (persp_sky && ortho_sky && persp_const) {
        dr_camera persp = test_camera(0), ortho = test_camera(1);
        test_camera_ray(persp_sky, &persp, "perspective");
        test_camera_ray(ortho_sky, &ortho, "orthographic");
        test_sphere_front(persp_sky);
        test_droplet_lod(persp_sky, &persp, "perspective");
        test_droplet_lod(ortho_sky, &ortho, "orthographic");
        test_screen_bound(persp_sky, &persp, "perspective");
        test_screen_bound(ortho_sky, &ortho, "orthographic");
        test_environment(persp_sky, 1);
        test_environment(persp_const, 0);
        test_opaque(persp_sky);
        test_droplet_layer(persp_sky);
    }
    glDeleteProgram(persp_sky);
    glDeleteProgram(ortho_sky);
    glDeleteProgram(persp_const);
    free(harness);
    gl_context_destroy(ctx);
    return th_finish("gl_pipeline_functions");
}
