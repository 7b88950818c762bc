/* test_lod_invalid.c — dr_lod_compute refuses every input outside its
 * domain: a radius, distance (perspective), Δp, sx or sy that is zero,
 * negative zero, negative, NaN or ±Inf, and a width or height ≤ 0, each
 * with DR_ERR_INVALID and a message naming the field (and with err = NULL);
 * a valid desc is accepted, and an orthographic one with distance 0 too
 * (the distance is documented as ignored there).
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "dropref/dr_optics.h"
#include "harness.h"

static void expect_invalid(dr_lod_desc d, const char *field, const char *what)
{
    dr_error err;
    memset(&err, 0, sizeof err);
    dr_lod out;
    dr_status st = dr_lod_compute(&d, &out, &err);
    th_check(st == DR_ERR_INVALID && err.status == DR_ERR_INVALID,
             "%s: status %d (want DR_ERR_INVALID)", what, (int)st);
    th_check(strstr(err.message, field) != NULL, "%s: message \"%s\" does not name '%s'", what,
             err.message, field);
    /* and a NULL error pointer is accepted */
    th_check(dr_lod_compute(&d, &out, NULL) == DR_ERR_INVALID, "%s with err = NULL", what);
}

static void invalid_inputs(void)
{
    dr_lod_desc ok = {1.0, 10.0, 640, 480, 1.5, 2.0, 0.5, 0, 64};
    const double bad[] = {0.0, -0.0, -1.0, NAN, HUGE_VAL, -HUGE_VAL};
    char what[96];
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        dr_lod_desc d;
        d = ok; d.radius = bad[i];
        snprintf(what, sizeof what, "radius = %g", bad[i]);
        expect_invalid(d, "radius", what);
        d = ok; d.distance = bad[i];
        snprintf(what, sizeof what, "distance = %g (perspective)", bad[i]);
        expect_invalid(d, "distance", what);
        d = ok; d.dp = bad[i];
        snprintf(what, sizeof what, "dp = %g", bad[i]);
        expect_invalid(d, "dp", what);
        d = ok; d.sx = bad[i];
        snprintf(what, sizeof what, "sx = %g", bad[i]);
        expect_invalid(d, "sx", what);
        d = ok; d.sy = bad[i];
        snprintf(what, sizeof what, "sy = %g", bad[i]);
        expect_invalid(d, "sy", what);
        d = ok; d.ortho = 1; d.sx = bad[i];
        snprintf(what, sizeof what, "sx = %g (ortho)", bad[i]);
        expect_invalid(d, "sx", what);
    }
    const int badi[] = {0, -1, -640};
    for (size_t i = 0; i < sizeof badi / sizeof badi[0]; i++) {
        dr_lod_desc d;
        d = ok; d.width = badi[i];
        snprintf(what, sizeof what, "width = %d", badi[i]);
        expect_invalid(d, "width", what);
        d = ok; d.height = badi[i];
        snprintf(what, sizeof what, "height = %d", badi[i]);
        expect_invalid(d, "height", what);
    }
    /* the valid one passes, and ortho ignores the distance (header: "ignored
     * when ortho") */
    dr_lod out;
    th_check(dr_lod_compute(&ok, &out, NULL) == DR_OK, "valid desc rejected");
    dr_lod_desc o = ok;
    o.ortho = 1;
    o.distance = 0;
    dr_error err;
    memset(&err, 0, sizeof err);
    th_check(dr_lod_compute(&o, &out, &err) == DR_OK,
             "ortho with distance 0 rejected (distance is documented as ignored): %s",
             err.message);
}

int main(void)
{
    invalid_inputs();
    return th_finish("test_lod_invalid");
}
