/* test_gl_pipeline_functions.c — the GLSL of the pipeline's geometry
 * (docs/model.md §3–§12: camera ray, sphere front hit, droplet LOD level,
 * sphere screen bound), run in a compute shader
 * (tests/gl/pipeline_harness.comp) on dense sweeps of inputs, against the
 * C function of the same formula (the sphere front hit and the screen bound
 * are one kernel of src/optics/kernels in both). The shading functions are
 * test_gl_pipeline_shading.c's.
 *
 * The inputs are rounded to float first and the C side is evaluated in
 * double on exactly those values, so a difference is the float evaluation's
 * own. Where a formula is sensitive to its inputs, each value is held to
 * its float rounding plus the allowance: how far the C result moves when
 * the inputs move by a few float ulps. Every quantity prints its largest
 * difference, where it occurs, and the bound it is held to.
 */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "pipeline_harness.h"
#include "sphere.h"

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

int main(void)
{
    gl_context *ctx = gtu_context_or_skip("gl_pipeline_functions", 4, 3, 0);
    char *harness = pipeline_harness_text();
    if (!harness) {
        gl_context_destroy(ctx);
        return th_finish("gl_pipeline_functions");
    }
    GLuint persp = build_harness(harness, 0, 1), ortho = build_harness(harness, 1, 1);
    if (persp && ortho) {
        dr_camera pc = test_camera(0), oc = test_camera(1);
        test_camera_ray(persp, &pc, "perspective");
        test_camera_ray(ortho, &oc, "orthographic");
        test_sphere_front(persp);
        test_droplet_lod(persp, &pc, "perspective");
        test_droplet_lod(ortho, &oc, "orthographic");
        test_screen_bound(persp, &pc, "perspective");
        test_screen_bound(ortho, &oc, "orthographic");
    }
    glDeleteProgram(persp);
    glDeleteProgram(ortho);
    free(harness);
    gl_context_destroy(ctx);
    return th_finish("gl_pipeline_functions");
}
