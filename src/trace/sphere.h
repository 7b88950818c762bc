/* sphere.h — the double-precision ray–sphere front hit. */
#ifndef DROPREF_TRACE_SPHERE_H
#define DROPREF_TRACE_SPHERE_H

#include "dropref/dr_types.h"

/* The entering intersection of the ray origin + t·dir (dir unit) with the
 * sphere (centre, radius): returns 1 and *t when the origin is strictly
 * outside the sphere and the line enters it at t ≥ 0; 0 otherwise (miss,
 * sphere behind, or origin inside or on the sphere). */
int dr_sphere_front_t(dr_vec3 origin, dr_vec3 dir, dr_vec3 centre,
                      double radius, double *t);

/* The hit at parameter t re-projected onto the sphere: *normal is the unit
 * vector from the centre toward origin + t·dir, *point = centre + r·normal. */
void dr_sphere_project(dr_vec3 origin, dr_vec3 dir, double t, dr_vec3 centre,
                       double radius, dr_vec3 *point, dr_vec3 *normal);

#endif
