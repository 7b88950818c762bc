/* test_gl_lod.c — the LOD sector formula of docs/model.md §2 (the kernels
 * of src/optics/kernels/lod.h and dr_lod_compute of optics.glsl), the
 * outer-ring sector, the bound-keeping level and the float inverse
 * trigonometry of common.glsl, in a compute shader
 * (tests/gl/optics_harness.comp) against the C oracle. Levels must agree
 * except within a stated band around their decision boundaries.
 */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dropref/dr_optics.h"
#include "gl_context.h"
#include "harness.h"
#include "optics_harness.h"

/* ---- level of detail ---------------------------------------------------- */

/* The level boundaries sit where ring_max_sector(L) = α; within this
 * relative distance a float α may land on the other side. */
static int near_level_boundary(double alpha, int level)
{
    const double tol = 2e-6;
    double hi = dr_lod_ring_max_sector(level);
    double lo = level > 1 ? dr_lod_ring_max_sector(level - 1) : (double)INFINITY;
    return fabs(hi - alpha) <= tol * alpha || fabs(lo - alpha) <= tol * alpha;
}

static void test_lod(GLuint program)
{
    printf("LOD (dr_lod_compute on kernels drk_lod_*): R, d, viewport, projection, dp sweeps; perspective and ortho\n");
    batch b = {0};
    static const int viewports[][2] = {{1280, 720}, {64, 48}, {1, 1}};
    static const double dps[] = {0.25, 0.5, 1.0, 2.0};
    static const int caps[] = {0, 16, 64};
    for (int vi = 0; vi < 3; vi++)
        for (int di = 0; di < 4; di++)
            for (int ortho = 0; ortho <= 1; ortho++)
                for (int ri = 0; ri <= 120; ri++)
                    for (int dd = 0; dd <= (ortho ? 0 : 8); dd++) {
                        float *r = batch_add(&b);
                        r[0] = fl(pow(10.0, -4.0 + 5.0 * ri / 120.0));
                        r[1] = fl(pow(10.0, -1.0 + 4.0 * dd / 8.0));
                        r[2] = (float)viewports[vi][0];
                        r[3] = (float)viewports[vi][1];
                        r[4] = fl(1.0 / tan(0.5 * 0.9) * 720.0 / 1280.0);
                        r[5] = fl(1.0 / tan(0.5 * 0.9));
                        r[6] = fl(dps[di]);
                        r[7] = (float)ortho;
                        r[8] = (float)caps[(ri + dd) % 3];
                    }
    batch lv = {0};
    for (int k = 0; k <= 4096; k++) {
        float *r = batch_add(&lv);
        r[0] = (float)k;                                /* level 0 .. 4096 */
        r[1] = fl(pow(10.0, -4.0 + 4.8 * k / 4096.0)); /* alpha 1e-4 .. 6.3 */
        r[2] = fl(-1.0 + 2.0 * k / 4096.0);            /* asin/acos argument */
        r[3] = fl(tan(-1.55 + 3.1 * k / 4096.0));      /* atan argument */
    }
    if (!run_batch(program, FN_LOD, &b) || !run_batch(program, FN_LEVELS, &lv)) {
        th_check(0, "LOD harness run failed");
        return;
    }
    STAT(al, "LOD alpha");
    long below_mismatch = 0, sectors_mismatch = 0, sectors_band = 0, level_mismatch = 0;
    long level_band = 0, derived_mismatch = 0;
    for (int i = 0; i < b.count; i++) {
        const float *in = rec_in(&b, i), *out = rec_out(&b, i);
        dr_lod_desc d = {0};
        d.radius = in[0];
        d.distance = in[1];
        d.width = (int)in[2];
        d.height = (int)in[3];
        d.sx = in[4];
        d.sy = in[5];
        d.dp = in[6];
        d.ortho = in[7] != 0.0f;
        d.cap = (int)in[8];
        dr_lod lod;
        if (dr_lod_compute(&d, &lod, NULL) != DR_OK) {
            th_check(0, "dr_lod_compute rejected record %d", i);
            continue;
        }
        stat_check(&al, out[0], lod.alpha, 0, "R=%.9g d=%.9g %dx%d dp=%.3g %s", d.radius,
                   d.distance, d.width, d.height, d.dp, d.ortho ? "ortho" : "persp");
        if ((out[1] != 0.0f) != (lod.below_tolerance != 0))
            below_mismatch++;
        double x = 2.0 * pi / lod.alpha;
        if ((int)out[2] != lod.sectors) {
            if (fabs(x - round(x)) <= 2e-6 * x)
                sectors_band++;
            else
                sectors_mismatch++;
        }
        int at_boundary = near_level_boundary(lod.alpha, lod.edge_level) ||
                          near_level_boundary(lod.alpha, (int)out[3]);
        if ((int)out[3] != lod.edge_level) {
            if (at_boundary)
                level_band++;
            else
                level_mismatch++;
        }
        /* The rest follows from the sectors and the edge level as in C; a
         * flipped sector count or edge level at a boundary carries over. */
        int sectors_ok = (int)out[2] == lod.sectors, edge_ok = (int)out[3] == lod.edge_level;
        if (sectors_ok && (int)out[4] != lod.paper_level)
            derived_mismatch++;
        if (edge_ok && ((int)out[5] != lod.level || (out[6] != 0.0f) != (lod.bound_holds != 0)))
            derived_mismatch++;
    }
    stat_report(&al, 0.0, 2e-6);
    printf("  %d LOD cases; sectors differing at a boundary: %ld; levels differing at a "
           "boundary: %ld\n", b.count, sectors_band, level_band);
    th_measure_le("LOD below_tolerance mismatches", (double)below_mismatch, 0.0);
    th_measure_le("LOD sector-count mismatches off a boundary", (double)sectors_mismatch, 0.0);
    th_measure_le("LOD bound-keeping level mismatches off a boundary", (double)level_mismatch,
                  0.0);
    th_measure_le("LOD paper level, capped level, bound_holds mismatches", (double)derived_mismatch,
                  0.0);

    STAT(rs, "outer-ring sector");
    STAT(as, "dr_asin");
    STAT(ac, "dr_acos");
    STAT(at, "dr_atan");
    long bk_mismatch = 0, bk_band = 0;
    for (int i = 0; i < lv.count; i++) {
        const float *in = rec_in(&lv, i), *out = rec_out(&lv, i);
        int level = (int)in[0];
        stat_check(&rs, out[0], dr_lod_ring_max_sector(level), 0, "level %d", level);
        int want = dr_lod_bound_keeping_level(in[1]);
        if ((int)out[1] != want) {
            if (near_level_boundary(in[1], want) || near_level_boundary(in[1], (int)out[1]))
                bk_band++;
            else
                bk_mismatch++;
        }
        stat_check(&as, out[2], asin(in[2]), 0, "x=%.9g", dbl(in[2]));
        stat_check(&ac, out[3], acos(in[2]), 0, "x=%.9g", dbl(in[2]));
        stat_check(&at, out[4], atan(in[3]), 0, "x=%.9g", dbl(in[3]));
    }
    stat_report(&rs, 0.0, 1e-6);
    printf("  bound-keeping levels differing at a boundary: %ld of %d\n", bk_band, lv.count);
    th_measure_le("bound-keeping level mismatches off a boundary", (double)bk_mismatch, 0.0);
    stat_report(&as, 5e-7, 0.0);
    stat_report(&ac, 5e-7, 0.0);
    stat_report(&at, 5e-7, 0.0);
    batch_free(&b);
    batch_free(&lv);
}

int main(void)
{
    gl_context *ctx = gtu_context_or_skip("gl_lod", 4, 3, 0);
    GLuint program = optics_harness_program();
    if (program) {
        test_lod(program);
    }
    glDeleteProgram(program);
    gl_context_destroy(ctx);
    return th_finish("gl_lod");
}
