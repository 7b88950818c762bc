/* dr_physical.h — the physical backend: droplets as exact smooth dielectric
 * spheres, path traced (docs/model.md §13).
 *
 * dr_render with desc.backend = "physical" renders the scene as
 * physics would: droplets refract and reflect by the Fresnel equations with
 * any number of internal reflections and total internal reflection, absorb
 * by Beer's law per channel along every internal segment; opaque objects are
 * Lambertian and shadowed; the directional light is a disc of the scene's
 * angular radius; the environment is a light, importance-sampled. A
 * unidirectional path tracer with next-event estimation and multiple
 * importance sampling estimates each pixel, and exact sun connections
 * through one droplet (the external connection of docs/model.md §13) carry
 * the sunlight a droplet refracts onto an opaque point; camera connections
 * carry the sunlight a droplet reflects or refracts straight into the
 * camera (the glints), splatted into the pixel where it lands and weighed
 * against pixel sampling by MIS. The liquid's
 * diffuse, roughness and specular_weight are the method's shading and play
 * no part; the effect switches do not apply.
 *
 * The result has beauty R, G, B, A; variance.R/G/B (spp > 1: the variance of
 * the pixel mean); one layer per path class (DR_PATH_CLASS_TABLE below,
 * <class>.R/G/B), which sum to beauty; and the model's depth.Z, normal.*,
 * id.id, layers.count from the pixel-centre ray. Every sample is a pure
 * function of (pixel, sample index, seed), every camera connection of
 * (droplet, sample index, seed), summed in a fixed order: the bits are the
 * same for any thread count, tiles and MPI ranks.
 */
#ifndef DROPREF_DR_PHYSICAL_H
#define DROPREF_DR_PHYSICAL_H

#include <stdint.h>

#include "dropref/dr_render.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The path classes, a partition of all light paths by what the camera path
 * meets before the light (docs/model.md §13 "path classes"):
 * X(NAME, layer name). With d the droplets the whole path visits and o its
 * opaque vertices:
 *   ENVIRONMENT      o = 0, d = 0: the environment or the light seen directly
 *   REFLECTED        o = 0, d = 1: one external reflection (R)
 *   TRANSMITTED      o = 0, d = 1: in and out, no internal reflection (TT)
 *   INTERNAL_1       o = 0, d = 1: one internal reflection (TRT)
 *   INTERNAL_2PLUS   o = 0, d = 1: two or more internal reflections
 *   MULTI_DROPLET    d ≥ 2: light through two or more droplets
 *   OPAQUE_DIRECT    o = 1, d = 0: an opaque surface lit directly
 *   OPAQUE_INDIRECT  o ≥ 1, the rest: interreflection, a surface seen or lit
 *                    through one droplet (shadows' refracted light, caustics) */
#define DR_PATH_CLASS_TABLE(X)                                                                 \
    X(ENVIRONMENT, environment)                                                                \
    X(REFLECTED, reflected)                                                                    \
    X(TRANSMITTED, transmitted)                                                                \
    X(INTERNAL_1, internal_1)                                                                  \
    X(INTERNAL_2PLUS, internal_2plus)                                                          \
    X(MULTI_DROPLET, multi_droplet)                                                            \
    X(OPAQUE_DIRECT, opaque_direct)                                                            \
    X(OPAQUE_INDIRECT, opaque_indirect)

typedef enum dr_path_class {
#define DR_PATH_CLASS_ROW(NAME, layer) DR_PATH_CLASS_##NAME,
    DR_PATH_CLASS_TABLE(DR_PATH_CLASS_ROW)
#undef DR_PATH_CLASS_ROW
    DR_PATH_CLASS_COUNT
} dr_path_class;

/* The layer name of a path class ("environment", ...); NULL out of range. */
const char *dr_path_class_name(int path_class);

typedef enum dr_polarization {
    /* Every interface weighs by the unpolarised R = (Rs + Rp)/2, as if light
     * were depolarised after each (the method's averaging). */
    DR_POLARIZATION_UNPOLARIZED = 0,
    /* s and p carried separately through each droplet (the plane of
     * incidence never changes inside a sphere: exact for one droplet),
     * averaged when the path leaves it. */
    DR_POLARIZATION_SP = 1
} dr_polarization;

#ifdef __cplusplus
}
#endif
#endif
