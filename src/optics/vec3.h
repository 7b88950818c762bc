/* vec3.h — the few vector operations the optics core needs (internal). */
#ifndef DROPREF_OPTICS_VEC3_H
#define DROPREF_OPTICS_VEC3_H

#include <math.h>

#include "dropref/dr_types.h"

static inline dr_vec3 v3(double x, double y, double z)
{
    dr_vec3 r = {x, y, z};
    return r;
}
static inline dr_vec3 v3_add(dr_vec3 a, dr_vec3 b) { return v3(a.x + b.x, a.y + b.y, a.z + b.z); }
static inline dr_vec3 v3_sub(dr_vec3 a, dr_vec3 b) { return v3(a.x - b.x, a.y - b.y, a.z - b.z); }
static inline dr_vec3 v3_scale(dr_vec3 a, double s) { return v3(a.x * s, a.y * s, a.z * s); }
static inline double v3_dot(dr_vec3 a, dr_vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
static inline dr_vec3 v3_cross(dr_vec3 a, dr_vec3 b)
{
    return v3(a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x);
}
static inline double v3_length(dr_vec3 a) { return sqrt(v3_dot(a, a)); }
/* a·s + b·t, the building block of directions written in a 2-vector basis. */
static inline dr_vec3 v3_combine(dr_vec3 a, double s, dr_vec3 b, double t)
{
    return v3(a.x * s + b.x * t, a.y * s + b.y * t, a.z * s + b.z * t);
}
static inline dr_vec3 v3_normalize(dr_vec3 a) { return v3_scale(a, 1.0 / v3_length(a)); }

/* Snell refraction when both cosines are known (docs/model.md §4 "Snell
 * refraction"): T = η D + (η cos θi − cos θt) N, N facing the incident side.
 * The one place the refracted direction is formed. */
static inline dr_vec3 snell_direction(dr_vec3 dir, dr_vec3 normal, double eta, double cos_i,
                                      double cos_t)
{
    return v3_combine(dir, eta, normal, eta * cos_i - cos_t);
}

/* sqrt(1 − x²) without the cancellation of 1 − x·x near |x| = 1. */
static inline double sqrt_one_minus_sq(double x)
{
    double s = (1.0 - x) * (1.0 + x);
    return s > 0.0 ? sqrt(s) : 0.0;
}

#endif
