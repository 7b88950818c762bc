/* sphere_trace_ref.h — the references of the connection tests: rays traced
 * through the unit circle (the plane of a sphere path) in long double by
 * vector Snell's law and mirror reflection, one chord at a time, with no
 * path map and no closed form of the connection.
 *
 * A ray of direction (1, 0) enters at the point (−cos φ, sin φ) (signed
 * incidence angle φ, impact parameter sin φ) and, after k internal
 * reflections, leaves at *exit_p along *exit_d; k = −1 reflects it off the
 * outside. Returns 0 when the ray cannot leave (total internal reflection
 * at the exit, only possible through rounding for a sphere).
 */
#ifndef DROPREF_TEST_SPHERE_TRACE_REF_H
#define DROPREF_TEST_SPHERE_TRACE_REF_H

#include <float.h>
#include <math.h>

typedef long double ld;

typedef struct lv {
    ld x, y;
} lv;

static inline lv lv_make(ld x, ld y)
{
    lv r = {x, y};
    return r;
}
static inline ld lv_dot(lv a, lv b) { return a.x * b.x + a.y * b.y; }
static inline ld lv_cross(lv a, lv b) { return a.x * b.y - a.y * b.x; }
static inline lv lv_add(lv a, lv b) { return lv_make(a.x + b.x, a.y + b.y); }
static inline lv lv_scale(lv a, ld s) { return lv_make(a.x * s, a.y * s); }

/* Vector Snell: d unit, nrm unit facing the incident side, eta = n1 / n2. */
static inline int lv_refract(lv d, lv nrm, ld eta, lv *out)
{
    ld ci = -lv_dot(d, nrm);
    ld s2 = eta * eta * (1 - ci * ci);
    if (s2 > 1) {
        if (s2 > 1 + 64 * LDBL_EPSILON)
            return 0;
        s2 = 1; /* grazing: the rounding of sin² θ above 1 */
    }
    *out = lv_add(lv_scale(d, eta), lv_scale(nrm, eta * ci - sqrtl(1 - s2)));
    return 1;
}

static inline lv lv_reflect(lv d, lv nrm) { return lv_add(d, lv_scale(nrm, -2 * lv_dot(d, nrm))); }

static inline int ref_trace(ld n, int k, ld phi, lv *exit_p, lv *exit_d)
{
    lv p = lv_make(-cosl(phi), sinl(phi)), d = lv_make(1, 0), t;
    if (k < 0) {
        *exit_p = p;
        *exit_d = lv_reflect(d, p);
        return 1;
    }
    if (!lv_refract(d, p, 1 / n, &t))
        return 0;
    d = t;
    for (int i = 0; i <= k; i++) {
        p = lv_add(p, lv_scale(d, -2 * lv_dot(p, d))); /* the chord's far end */
        p = lv_scale(p, 1 / sqrtl(lv_dot(p, p)));
        if (i < k)
            d = lv_reflect(d, p);
    }
    if (!lv_refract(d, lv_scale(p, -1), n, &t))
        return 0;
    *exit_p = p;
    *exit_d = t;
    return 1;
}

#endif
