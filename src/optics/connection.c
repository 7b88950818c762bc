/* connection.c — model.md §13 "external connection": the light paths from
 * a directional light through one sphere to a point outside it.
 *
 * Every such path lies in the plane of the light direction L, the centre and
 * the point x (a ray through a sphere never leaves the plane of its
 * direction and the centre). In that plane (e1 = L, e2 the unit component of
 * x perpendicular to L, x = d (cos ψ, sin ψ), 0 < ψ < π) a ray of direction
 * e1 with signed impact parameter b = sin φ enters at (−cos φ, sin φ), and
 * after k internal reflections leaves at the polar angle θe along the angle
 * α of the sphere path map (order −1: reflected at the entry point,
 * θe = π − φ, α = π − 2φ). The exit line passes x, ahead of the exit point,
 * exactly where the connection angle G(φ) = α + asin(sin φ / d) is ψ modulo
 * 2π; connection_branches.c brackets every such root from closed forms.
 *
 * The path density (the Jacobian the method ignores) follows from étendue:
 * a beam element of area |b| db dψ_L (ψ_L the azimuth about the axis
 * through the centre along L) reaches x over |dh/db| db · x2 dψ_L, h the
 * miss (the signed distance from x to the exit line), and at a root
 * dh/dφ = −sqrt(d² − sin² φ) G'(φ), so
 *
 *     dω_x / dω_L = |sin φ| cos φ / (x2 |dh/dφ|)
 *                 = |sin φ| cos φ / (x2 sqrt(d² − sin² φ) |G'(φ)|).
 */
#include <math.h>

#include "connection_internal.h"
#include "dropref/dr_optics.h"
#include "vec3.h"

static const double pi = 3.14159265358979323846264338327950288;
static const double half_pi = 1.57079632679489661923132169163975144;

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

void connection_fill_path(double n, int order, double phi, dr_vec3 e1, dr_vec3 e2,
                          dr_sphere_path *p)
{
    double dbeta;
    double beta = refraction_angle(n, phi, &dbeta);
    double th, al;
    dr_sphere_path_map(n, order, phi, &th, &al);
    p->phi = phi;
    p->beta = beta;
    p->order = order;
    p->entry_point = v3_combine(e1, -cos(phi), e2, sin(phi));
    p->exit_point = v3_combine(e1, cos(th), e2, sin(th));
    p->exit_dir = v3_combine(e1, cos(al), e2, sin(al));
    /* Entry and exit cross at φ (from outside) and β (from inside): one
     * transmittance each; every internal reflection is at β from inside,
     * whose reflectance equals that at φ from outside (reciprocity). The
     * external reflection is one reflectance at φ. */
    dr_fresnel f = dr_fresnel_sp(n, cos(phi), DR_FROM_OUTSIDE);
    if (order < 0) {
        p->beta = 0.0;
        p->length = 0.0;
        p->ws = f.rs;
        p->wp = f.rp;
        p->w = f.r;
    } else {
        p->length = (order + 1) * 2.0 * cos(beta);
        p->ws = f.ts * f.ts * pow(f.rs, order);
        p->wp = f.tp * f.tp * pow(f.rp, order);
        p->w = f.t * f.t * pow(f.r, order);
    }
}

dr_connection_result dr_connect_external(double n, dr_vec3 light, dr_vec3 point, int order)
{
    dr_connection_result r;
    r.count = 0;
    double x1 = v3_dot(point, light);
    dr_vec3 perp = v3_combine(point, 1.0, light, -x1);
    double x2 = v3_length(perp);
    double d = v3_length(point);
    if (!(x2 > 1e-14 * fmax(1.0, d)) || order < -1 || !(d > 1.0))
        return r; /* on the axis: a focus of the whole ring, density infinite */
    dr_vec3 e2 = v3_scale(perp, 1.0 / x2);
    branch_map m = {n, d, order};
    double phi[DR_CONNECTION_MAX_PATHS], residual[DR_CONNECTION_MAX_PATHS];
    int roots = branch_roots(&m, atan2(x2, x1), phi, residual, DR_CONNECTION_MAX_PATHS);
    for (int i = 0; i < roots; i++) {
        dr_sphere_path *p = &r.paths[r.count++];
        connection_fill_path(n, order, phi[i], light, e2, p);
        double th, al;
        dr_sphere_path_map(n, order, phi[i], &th, &al);
        double ru = x1 - cos(th), rv = x2 - sin(th);
        p->distance = sqrt(ru * ru + rv * rv);
        double slope, s = sin(phi[i]);
        (void)branch_angle(&m, phi[i], &slope);
        double dh = sqrt((d - s) * (d + s)) * fabs(slope); /* |dh/dφ| */
        p->jacobian = dh != 0.0 ? fabs(s) * cos(phi[i]) / (x2 * dh) : HUGE_VAL;
        /* The miss h(φ) = o × (x − E), reported as the residual. */
        p->residual = cos(al) * rv - sin(al) * ru;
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
