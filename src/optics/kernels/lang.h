/* lang.h — the language of the optics kernels: the subset C11 and GLSL 4.00
 * share, with the few words they spell differently defined here, side by
 * side.
 *
 * A kernel (a file of src/optics/kernels/) is a formula of docs/model.md
 * written once. The C oracle includes it (real = double, vectors dr_vec3,
 * libm); the GL path gets the same text embedded by src/gl/embed_shaders.py
 * (real = float, vectors vec3, GLSL builtins), with its #include lines
 * commented out and DRK_GLSL defined by common.glsl in front of it.
 *
 * The rules that keep one text valid in both:
 *  - kernels are pure functions of values: arguments in, one value or one
 *    struct out (DRK_STRUCT ... DRK_END), no pointers, no out parameters;
 *    a C wrapper adapts the result to the public API of dr_optics.h;
 *  - a struct is declared, then its fields assigned (no initialiser lists,
 *    no constructors); arrays the same, element by element;
 *  - every int → real conversion is DRK_REAL(x), every truncation DRK_INT(x);
 *  - vectors only through the v3_* operations below (C has no operators on
 *    structs); builtins C and GLSL spell alike (sqrt, exp, sin, cos, tan,
 *    ceil) are used as they are, the others through drk_*;
 *  - a literal is written with a decimal point and no suffix (double in C,
 *    float in GLSL); a constant that depends on the precision (a tolerance,
 *    an underflow threshold) is chosen by #ifdef DRK_GLSL next to its use;
 *  - no identifier that either language reserves (GLSL: length, distance,
 *    sample, input, output, ...; C: the names of <math.h>) and no "__".
 * Where the two languages must compute a quantity differently (a form that
 * keeps float accuracy, a guard only float needs), that part stays out of
 * the kernel, in the caller of each side, and says so there.
 *
 * The C half is compiled with the oracle's flags (-ffp-contract=off, no
 * fast math): a kernel's C result is the bit pattern the expression order
 * written here gives.
 */
#ifndef DROPREF_KERNELS_LANG_H
#define DROPREF_KERNELS_LANG_H

#ifdef DRK_GLSL

#define drk_real float
#define drk_vec3 vec3
#define DRK_FN
#define DRK_STRUCT(name) struct name {
#define DRK_END(name) };
#define DRK_REAL(x) float(x)
#define DRK_INT(x) int(x)
#define DRK_EPSILON DR_FLT_EPSILON
#define DRK_INFINITY uintBitsToFloat(0x7f800000u)

#define drk_abs(x) abs(x)
#define drk_min(a, b) min(a, b)
#define drk_max(a, b) max(a, b)
#define drk_hypot(x, y) length(vec2(x, y))
/* GLSL leaves the accuracy of asin/acos/atan to the implementation (Mesa's
 * are off by ~1e-4): common.glsl's float-accurate polynomials stand in. */
#define drk_asin(x) dr_asin(x)
#define drk_acos(x) dr_acos(x)
#define drk_atan(x) dr_atan(x)
/* copysign(1, x), −0 included (common.glsl reads the sign bit). */
#define drk_sign_one(x) dr_sign_bit_one(x)

#define v3(x, y, z) vec3(x, y, z)
#define v3_add(a, b) ((a) + (b))
#define v3_sub(a, b) ((a) - (b))
#define v3_scale(a, s) ((a) * (s))
#define v3_dot(a, b) dot(a, b)
#define v3_cross(a, b) cross(a, b)
#define v3_length(a) length(a)
#define v3_combine(a, s, b, t) ((a) * (s) + (b) * (t))
#define v3_normalize(a) normalize(a)

#else /* C */

#include <float.h>
#include <math.h>
#include <stdbool.h>

#include "dropref/dr_tables.h"
#include "dropref/dr_types.h"

#define drk_real double
#define drk_vec3 dr_vec3
/* Kernels are small and called in the oracle's hot loops: inlined always,
 * so that their struct arguments and results live in registers. */
#if defined(__GNUC__)
#define DRK_FN static inline __attribute__((always_inline))
#else
#define DRK_FN static inline
#endif
#define DRK_STRUCT(name) typedef struct name {
#define DRK_END(name) } name;
#define DRK_REAL(x) ((double)(x))
#define DRK_INT(x) ((int)(x))
#define DRK_EPSILON DBL_EPSILON
#define DRK_INFINITY ((double)INFINITY)

#define drk_abs(x) fabs(x)
#define drk_min(a, b) fmin(a, b)
#define drk_max(a, b) fmax(a, b)
#define drk_hypot(x, y) hypot(x, y)
#define drk_asin(x) asin(x)
#define drk_acos(x) acos(x)
#define drk_atan(x) atan(x)
#define drk_sign_one(x) copysign(1.0, x)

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

#endif

/* sqrt(1 − x²) as sqrt((1 − x)(1 + x)), clamped at 0: no cancellation of
 * 1 − x·x near |x| = 1. The one function every kernel shares. */
DRK_FN drk_real sqrt_one_minus_sq(drk_real x)
{
    drk_real s = (1.0 - x) * (1.0 + x);
    return s > 0.0 ? sqrt(s) : 0.0;
}

#endif
