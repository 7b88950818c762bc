/* connection.c — model.md §13 "external connection": the light paths from
 * a directional light through one sphere to a point outside it.
 *
 * Every such path lies in the plane of the light direction L, the centre and
 * the point x (a ray through a sphere never leaves the plane of its
 * direction and the centre). In that plane (e1 = L, e2 the unit component of
 * x perpendicular to L, x = (x1, x2), x2 > 0) a ray of direction e1 with
 * signed impact parameter b = sin φ enters at (−cos φ, sin φ), and after k
 * internal reflections leaves at the polar angle θe along the angle α of
 * the sphere path map (order −1: reflected at the entry point, θe = π − φ,
 * α = π − 2φ). The condition "the exit ray passes through x" is the
 * zero of the miss
 *
 *     h(φ) = o(φ) × (x − E(φ))     (2-D cross product, o unit: the signed
 *                                   distance from x to the exit line),
 *
 * with x ahead of the exit point, o · (x − E) > 0. h is smooth on
 * [−π/2, π/2]; its derivative is known in closed form, so the interval is
 * split at the zeros of h' (found by sign changes on a grid and bisection)
 * into pieces on which h is monotonic, and each piece holds at most one
 * root, bracketed by the sign of h at its ends and polished by safeguarded
 * Newton steps — as the entry solve (§6) does for its residual.
 *
 * The path density (the Jacobian the method ignores) follows from étendue:
 * a beam element of area |b| db dψ (ψ the azimuth about the axis through
 * the centre along L) reaches x over |dh/db| db · x2 dψ, so
 *
 *     dω_x / dω_L = |b| / (x2 |dh/db|) = |sin φ| cos φ / (x2 |dh/dφ|).
 */
#include <float.h>
#include <math.h>

#include "dropref/dr_optics.h"
#include "vec3.h"

static const double pi = 3.14159265358979323846264338327950288;
static const double half_pi = 1.57079632679489661923132169163975144;

/* Grid of the monotonicity scan: h' is evaluated at GRID + 1 points. */
enum { GRID = 48 };

typedef struct miss_ctx {
    double n;
    int order;
    double x1, x2; /* the point in the plane frame */
} miss_ctx;

static double refraction_angle(double n, double phi, double *dbeta)
{
    double s = sin(phi) / n;
    double cos_beta = sqrt_one_minus_sq(s);
    /* dβ/dφ = cos φ / (n cos β); at n = 1 it is 1 (β = φ), also at grazing. */
    if (n == 1.0)
        *dbeta = 1.0;
    else
        *dbeta = cos_beta > 0.0 ? cos(phi) / (n * cos_beta) : 0.0;
    return n == 1.0 ? phi : asin(s);
}

void dr_sphere_path_map(double n, int order, double phi, double *theta_exit,
                        double *alpha_exit)
{
    if (order < 0) {
        /* The external reflection: out where it came in, mirrored. */
        *theta_exit = pi - phi;
        *alpha_exit = pi - 2.0 * phi;
        return;
    }
    double dbeta;
    double beta = refraction_angle(n, phi, &dbeta);
    double chord_turn = pi - 2.0 * beta; /* central angle of one chord */
    *theta_exit = pi - phi - (order + 1) * chord_turn;
    *alpha_exit = -(2.0 * (phi - beta) + order * chord_turn);
}

/* h(φ), h'(φ) and the forward test. */
static double miss(const miss_ctx *c, double phi, double *slope, int *ahead)
{
    double th, al, dth, dal;
    if (c->order < 0) {
        th = pi - phi;
        al = pi - 2.0 * phi;
        dth = -1.0;
        dal = -2.0;
    } else {
        double dbeta;
        double beta = refraction_angle(c->n, phi, &dbeta);
        double chord_turn = pi - 2.0 * beta;
        th = pi - phi - (c->order + 1) * chord_turn;
        al = -(2.0 * (phi - beta) + c->order * chord_turn);
        dth = -1.0 + 2.0 * (c->order + 1) * dbeta;
        dal = dth - 1.0;
    }
    double eu = cos(th), ev = sin(th), ou = cos(al), ov = sin(al);
    double ru = c->x1 - eu, rv = c->x2 - ev;
    double h = ou * rv - ov * ru;
    if (slope) {
        /* d/dφ of o × r with o' = α'(−ov, ou) and r' = −E' = −θe'(−ev, eu). */
        double dou = -dal * ov, dov = dal * ou;
        double dru = dth * ev, drv = -dth * eu;
        *slope = dou * rv - dov * ru + ou * drv - ov * dru;
    }
    if (ahead)
        *ahead = ou * ru + ov * rv > 0.0;
    return h;
}

static double miss_slope(const miss_ctx *c, double phi)
{
    double s;
    (void)miss(c, phi, &s, NULL);
    return s;
}

/* A zero of h' in [a, b] (signs differ at the ends): regula falsi with
 * the Illinois modification, to a bracket of 1e-13 (the split point only
 * has to separate the monotonic pieces; the roots are polished apart). */
static double slope_zero(const miss_ctx *c, double a, double sa, double b)
{
    double sb = miss_slope(c, b);
    int side = 0;
    for (int it = 0; it < 100 && b - a > 1e-13; it++) {
        double m = (sa - sb) != 0.0 ? b - sb * (b - a) / (sb - sa) : 0.5 * (a + b);
        if (!(m > a && m < b))
            m = 0.5 * (a + b);
        double sm = miss_slope(c, m);
        if (sm == 0.0)
            return m;
        if ((sm < 0.0) == (sa < 0.0)) {
            a = m;
            sa = sm;
            if (side == -1)
                sb *= 0.5;
            side = -1;
        } else {
            b = m;
            sb = sm;
            if (side == 1)
                sa *= 0.5;
            side = 1;
        }
    }
    return 0.5 * (a + b);
}

/* The root of h in [a, b] (h(a), h(b) of opposite signs), safeguarded
 * Newton with bisection fallback, to a step of a few ulp. */
static double miss_root(const miss_ctx *c, double a, double ha, double b, double hb,
                        double *residual)
{
    double t = a + (b - a) * (ha / (ha - hb));
    if (!(t > a && t < b))
        t = 0.5 * (a + b);
    for (int it = 0; it < 200; it++) {
        double slope;
        double ht = miss(c, t, &slope, NULL);
        if (ht == 0.0) {
            *residual = 0.0;
            return t;
        }
        if ((ht < 0.0) == (ha < 0.0)) {
            a = t;
            ha = ht;
        } else {
            b = t;
            hb = ht;
        }
        double next = slope != 0.0 ? t - ht / slope : 0.5 * (a + b);
        if (!(next > a && next < b))
            next = 0.5 * (a + b);
        /* φ lies in [−π/2, π/2]: an absolute step of 2 ulp of 1 is the
         * precision of h itself (a relative test would never end at φ ≈ 0). */
        if (fabs(next - t) <= 2.0 * DBL_EPSILON || b - a <= 4.0 * DBL_EPSILON) {
            t = next;
            break;
        }
        t = next;
    }
    *residual = miss(c, t, NULL, NULL);
    return t;
}

static void add_path(const miss_ctx *c, dr_vec3 e1, dr_vec3 e2, double phi, double residual,
                     dr_connection_result *r)
{
    if (r->count == DR_CONNECTION_MAX_PATHS)
        return; /* defensive: more than the geometry gives */
    double slope;
    int ahead;
    (void)miss(c, phi, &slope, &ahead);
    if (!ahead)
        return; /* the exit line passes x behind the exit point */
    double dbeta;
    double beta = refraction_angle(c->n, phi, &dbeta);
    double th, al;
    dr_sphere_path_map(c->n, c->order, phi, &th, &al);
    dr_sphere_path p;
    p.phi = phi;
    p.beta = beta;
    p.order = c->order;
    p.entry_point = v3_combine(e1, -cos(phi), e2, sin(phi));
    p.exit_point = v3_combine(e1, cos(th), e2, sin(th));
    p.exit_dir = v3_combine(e1, cos(al), e2, sin(al));
    double ru = c->x1 - cos(th), rv = c->x2 - sin(th);
    p.distance = sqrt(ru * ru + rv * rv);
    /* Entry and exit cross at φ (from outside) and β (from inside): one
     * transmittance each; every internal reflection is at β from inside,
     * whose reflectance equals that at φ from outside (reciprocity). The
     * external reflection is one reflectance at φ. */
    dr_fresnel f = dr_fresnel_sp(c->n, cos(phi), DR_FROM_OUTSIDE);
    if (c->order < 0) {
        p.beta = 0.0;
        p.length = 0.0;
        p.ws = f.rs;
        p.wp = f.rp;
        p.w = f.r;
    } else {
        p.length = (c->order + 1) * 2.0 * cos(beta);
        p.ws = f.ts * f.ts * pow(f.rs, c->order);
        p.wp = f.tp * f.tp * pow(f.rp, c->order);
        p.w = f.t * f.t * pow(f.r, c->order);
    }
    double b_sin = fabs(sin(phi));
    p.jacobian = slope != 0.0 ? b_sin * cos(phi) / (c->x2 * fabs(slope)) : HUGE_VAL;
    p.residual = residual;
    int i = r->count++;
    while (i > 0 && r->paths[i - 1].phi > p.phi) {
        r->paths[i] = r->paths[i - 1];
        i--;
    }
    r->paths[i] = p;
}

dr_connection_result dr_connect_external(double n, dr_vec3 light, dr_vec3 point, int order)
{
    dr_connection_result r;
    r.count = 0;
    double x1 = v3_dot(point, light);
    dr_vec3 perp = v3_combine(point, 1.0, light, -x1);
    double x2 = v3_length(perp);
    if (!(x2 > 1e-14 * fmax(1.0, v3_length(point))) || order < -1)
        return r; /* on the axis: a focus of the whole ring, density infinite */
    dr_vec3 e2 = v3_scale(perp, 1.0 / x2);
    miss_ctx c = {n, order, x1, x2};

    /* Breakpoints: the ends and every zero of h' found on the grid. */
    double cut[GRID + 2];
    int cuts = 0;
    cut[cuts++] = -half_pi;
    double prev_phi = -half_pi, prev_s = miss_slope(&c, -half_pi);
    for (int i = 1; i <= GRID; i++) {
        double phi = i == GRID ? half_pi : -half_pi + pi * i / GRID;
        double s = miss_slope(&c, phi);
        if (s == 0.0 && i < GRID)
            cut[cuts++] = phi;
        else if ((s < 0.0) != (prev_s < 0.0) && prev_s != 0.0)
            cut[cuts++] = slope_zero(&c, prev_phi, prev_s, phi);
        prev_phi = phi;
        prev_s = s;
    }
    cut[cuts++] = half_pi;

    for (int k = 0; k + 1 < cuts; k++) {
        double a = cut[k], b = cut[k + 1];
        if (!(b > a))
            continue;
        double ha = miss(&c, a, NULL, NULL), hb = miss(&c, b, NULL, NULL);
        double residual = 0.0, phi;
        if (ha == 0.0)
            phi = a;
        else if (hb == 0.0)
            continue; /* taken as the start of the next piece */
        else if ((ha < 0.0) != (hb < 0.0))
            phi = miss_root(&c, a, ha, b, hb, &residual);
        else
            continue;
        /* A root at a shared breakpoint must not be counted twice. */
        if (r.count > 0 && fabs(r.paths[r.count - 1].phi - phi) <= 1e-13)
            continue;
        add_path(&c, light, e2, phi, residual, &r);
    }
    return r;
}

void dr_exit_angle_range(double n, int order, double *lo, double *hi)
{
    enum { STEPS = 4096 };
    double a = pi, b = 0.0, prev = 0.0;
    double max_jump = 0.0;
    for (int i = 0; i <= STEPS; i++) {
        double phi = half_pi * i / STEPS, th, al;
        dr_sphere_path_map(n, order, phi, &th, &al);
        double g = acos(cos(al)); /* the angle between the exit direction and L */
        a = fmin(a, g);
        b = fmax(b, g);
        if (i > 0)
            max_jump = fmax(max_jump, fabs(g - prev));
        prev = g;
    }
    /* Between two samples the angle moves by at most the largest step seen
     * (it is smooth away from the fold of acos at 0 and π, where the range
     * is clamped anyway). */
    *lo = fmax(0.0, a - 2.0 * max_jump);
    *hi = fmin(pi, b + 2.0 * max_jump);
}
