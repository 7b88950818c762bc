/* pipeline_permutations.h — the shader permutations of the droplet pipeline
 * besides the effects (which are dr_tables.h's DR_EFFECT_TABLE), as one
 * X-macro table: X(NAME, values), values 2 for a switch (#define NAME 1 when
 * on, absent when off) or the number of values of a multi-valued one
 * (#define NAME 0 .. values − 1). pipeline_programs.c sets them; the
 * generated tables.glsl defaults each to 0; the build-time check compiles
 * every stage with all of them on (each value of a multi-valued one) and off.
 *
 *   PL_CAMERA_ORTHO  orthographic camera (else perspective)
 *   PL_POLE_AXIS     hemisphere pole = −view axis (orthographic, or
 *                    render.hemisphere_pole = "view_axis"); else toward the eye
 *   PL_ENV           environment type: 0 constant, 1 cubemap, 2 lat-long, 3 sky
 *                    (the dr_environment_type values)
 *   PL_EXACT_NORMAL  the fragment normal from the view ray ∩ sphere
 *   PL_PEEL          depth peeling: discard what is not behind the last layer
 *   PL_COUNT_ONLY    a peel that only counts layers (no shading)
 *   PL_CASCADE       the culling pass tests against the previous layer
 *   PL_LOD_CULL      the culling pass drops droplets below LOD tolerance
 *   PL_IMPOSTOR      the draw pass rasterises impostor quads (impostor.geom)
 *                    and the fragment shader meets the ray with the sphere
 */
#ifndef DROPREF_GL_PIPELINE_PERMUTATIONS_H
#define DROPREF_GL_PIPELINE_PERMUTATIONS_H

#define PL_PERMUTATION_TABLE(X)                                                                \
    X(PL_CAMERA_ORTHO, 2)                                                                      \
    X(PL_POLE_AXIS, 2)                                                                         \
    X(PL_ENV, 4)                                                                               \
    X(PL_EXACT_NORMAL, 2)                                                                      \
    X(PL_PEEL, 2)                                                                              \
    X(PL_COUNT_ONLY, 2)                                                                        \
    X(PL_CASCADE, 2)                                                                           \
    X(PL_LOD_CULL, 2)                                                                          \
    X(PL_IMPOSTOR, 2)

#endif
