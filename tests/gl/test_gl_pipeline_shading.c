/* test_gl_pipeline_shading.c — the GLSL of the pipeline's shading
 * (docs/model.md §8–§10: sky radiance, environment lookup, opaque shading,
 * the droplet layer through the optics kernels), run in a compute shader
 * (tests/gl/pipeline_harness.comp) on dense sweeps of inputs, against the
 * C functions of the same name. As in test_gl_pipeline_functions.c the
 * inputs are rounded to float first; where a formula is sensitive to its
 * inputs (the terminator, TIR, the caustic), each value is held to its
 * float rounding plus the allowance: how far the C result moves when the
 * inputs move by a few float ulps.
 */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "opaque_shading.h"
#include "pipeline_harness.h"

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
    gl_context *ctx = gtu_context_or_skip("gl_pipeline_shading", 4, 3, 0);
    char *harness = pipeline_harness_text();
    if (!harness) {
        gl_context_destroy(ctx);
        return th_finish("gl_pipeline_shading");
    }
    GLuint persp_sky = build_harness(harness, 0, 1), persp_const = build_harness(harness, 0, 0);
    if (persp_sky && persp_const) {
        test_environment(persp_sky, 1);
        test_environment(persp_const, 0);
        test_opaque(persp_sky);
        test_droplet_layer(persp_sky);
    }
    glDeleteProgram(persp_sky);
    glDeleteProgram(persp_const);
    free(harness);
    gl_context_destroy(ctx);
    return th_finish("gl_pipeline_shading");
}
