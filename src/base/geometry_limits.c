/* geometry_limits.c — the rule of dr_geometry_limits.h, shared by the scene
 * loader and the tracer so that both accept exactly the same geometry. */
#include "dropref/dr_geometry_limits.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

/* The shortest %g form that reads back to v, so a message never shows a
 * rounded value that would itself pass the check. Called only on the way to
 * a refusal: a droplet that passes costs comparisons only. */
static void format_double(double v, char buf[32])
{
    snprintf(buf, 32, "%.15g", v);
    if (strtod(buf, NULL) != v)
        snprintf(buf, 32, "%.17g", v);
}

static void set_part(dr_droplet_part *part, dr_droplet_part value)
{
    if (part)
        *part = value;
}

dr_status dr_droplet_check(const dr_droplet *d, dr_droplet_part *part, dr_error *err)
{
    const double c[3] = {d->center.x, d->center.y, d->center.z};
    char a[32], b[32], e[32];
    for (int k = 0; k < 3; k++) {
        if (!isfinite(c[k])) {
            set_part(part, (dr_droplet_part)k);
            format_double(c[0], a);
            format_double(c[1], b);
            format_double(c[2], e);
            return dr_error_set(err, DR_ERR_INVALID, "centre (%s, %s, %s) is not finite", a, b,
                                e);
        }
    }
    if (!isfinite(d->radius) || !(d->radius > 0.0)) {
        set_part(part, DR_DROPLET_RADIUS);
        format_double(d->radius, a);
        return dr_error_set(err, DR_ERR_INVALID, "radius %s is not a finite positive number", a);
    }
    if (d->radius < DR_RADIUS_MIN) {
        set_part(part, DR_DROPLET_RADIUS);
        format_double(d->radius, a);
        format_double(DR_RADIUS_MIN, b);
        return dr_error_set(err, DR_ERR_INVALID,
                            "radius %s is below %s (its square underflows double precision)", a,
                            b);
    }
    int far_axis = 0;
    for (int k = 1; k < 3; k++)
        if (fabs(c[k]) > fabs(c[far_axis]))
            far_axis = k;
    double extent = fabs(c[far_axis]) + d->radius;
    if (!(extent <= DR_COORDINATE_MAX)) {
        /* The radius alone past the limit is the radius's fault. */
        set_part(part, d->radius > DR_COORDINATE_MAX ? DR_DROPLET_RADIUS
                                                     : (dr_droplet_part)far_axis);
        format_double(extent, a);
        format_double(DR_COORDINATE_MAX, b);
        return dr_error_set(err, DR_ERR_INVALID,
                            "|centre| + radius = %s exceeds %s (Embree's float range, "
                            "dr_geometry_limits.h)",
                            a, b);
    }
    return DR_OK;
}

dr_status dr_vertex_check(const float p[3], dr_error *err)
{
    for (int k = 0; k < 3; k++) {
        double v = (double)p[k];
        if (!isfinite(v) || fabs(v) > DR_COORDINATE_MAX) {
            char a[32], b[32];
            format_double(v, a);
            format_double(DR_COORDINATE_MAX, b);
            return dr_error_set(err, DR_ERR_INVALID,
                                "coordinate %d is %s (must be finite, |x| <= %s)", k, a, b);
        }
    }
    return DR_OK;
}
