/* test_float_rounding.c — a double rounded to float and widened back keeps
 * the float's value: (double)(float)x. The GL tests hand the C references
 * exactly the values the shaders' uniforms hold this way, and the tracer's
 * conservative bounds (dr_float_down/up) compare a rounded value with the
 * original. GCC 12.2 at -O2 vectorises a pair of such round trips inside a
 * struct copy (the SLP vectoriser) and drops the rounding of both lanes, so
 * meson.build turns that vectoriser off for GCC; this test is the
 * regression test of that flag (it fails without it on GCC 12.2). The
 * inputs come from outside the function, so nothing is folded at compile
 * time. */
#include <stdio.h>
#include <string.h>

#include "dropref/dr_camera.h"
#include "harness.h"

static inline float to_float(double x) { return (float)x; }

static dr_vec3 rounded(dr_vec3 v)
{
    dr_vec3 r = {to_float(v.x), to_float(v.y), to_float(v.z)};
    return r;
}

/* The shape GCC 12.2 miscompiled: a struct copied whole, one member
 * replaced by its rounded value. */
__attribute__((noinline)) static dr_camera rounded_camera(const dr_camera *c)
{
    dr_camera r = *c;
    r.position = rounded(c->position);
    return r;
}

__attribute__((noinline)) static void rounded_pairs(const double *in, double *out, int n)
{
    for (int i = 0; i + 1 < n; i += 2) {
        out[i] = (double)(float)in[i];
        out[i + 1] = (double)(float)in[i + 1];
    }
}

int main(int argc, char **argv)
{
    (void)argv;
    /* argc is 1: values the compiler cannot know. */
    double scale = (double)argc;
    dr_camera cam;
    memset(&cam, 0, sizeof cam);
    cam.position = (dr_vec3){0.3 * scale, 1.2 * scale, 4.7 * scale};
    dr_camera fc = rounded_camera(&cam);
    const double want[3] = {(double)0.3f, (double)1.2f, (double)4.7f};
    const double got[3] = {fc.position.x, fc.position.y, fc.position.z};
    for (int k = 0; k < 3; k++)
        th_check(got[k] == want[k], "struct copy, lane %d: got %a, the float is %a", k, got[k],
                 want[k]);
    double in[8], out[8];
    for (int i = 0; i < 8; i++)
        in[i] = (0.1 + 0.37 * i) * scale;
    rounded_pairs(in, out, 8);
    for (int i = 0; i < 8; i++)
        th_check(out[i] == (double)(float)((0.1 + 0.37 * i)), "pairs, lane %d: got %a", i, out[i]);
    th_check(fc.position.x != cam.position.x, "0.3 is no float: rounding must change it");
    return th_finish("float_rounding");
}
