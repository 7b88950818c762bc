/* connection_internal.h — the pieces the external and the directional
 * connection share (docs/model.md §13 "Analytic brackets"): the exit angle
 * G(φ) of a path family and the enumeration of its roots, and the filling
 * of one dr_sphere_path. Internal to src/optics. */
#ifndef DROPREF_OPTICS_CONNECTION_INTERNAL_H
#define DROPREF_OPTICS_CONNECTION_INTERNAL_H

#include "dropref/dr_optics.h"

/* The family of paths of `order` internal reflections through the unit
 * sphere of index n toward a point at distance d from the centre (d > 1;
 * HUGE_VAL: toward a direction, the far field). */
typedef struct branch_map {
    double n;
    double d;
    int order;
} branch_map;

/* **Connection angle** G(φ) = −kπ − 2φ + 2(k + 1) β_n(φ) + β_d(φ), with
 * β_x(φ) = asin(sin φ / x) (β_d = 0 in the far field): the exit line of the
 * path entering at φ passes the point iff G(φ) ≡ ψ (mod 2π), ψ the polar
 * angle of the point in the plane frame. *slope (may be NULL) gets G'(φ). */
double branch_angle(const branch_map *m, double phi, double *slope);

/* Every φ ∈ [−π/2, π/2] with G(φ) ≡ psi (mod 2π), ascending, at most max of
 * them; residual[i] = G(φ_i) − (psi + 2π m_i). Returns the count. */
int branch_roots(const branch_map *m, double psi, double *phi, double *residual, int max);

/* The path entering at φ in the plane frame (e1 = the light, e2): entry and
 * exit points, exit direction, β, internal length and the Fresnel products
 * of docs/model.md §13. distance, jacobian and residual are left for the
 * caller. */
void connection_fill_path(double n, int order, double phi, dr_vec3 e1, dr_vec3 e2,
                          dr_sphere_path *p);

#endif
