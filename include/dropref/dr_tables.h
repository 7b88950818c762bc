/* dr_tables.h — the tables the C code and the GLSL shaders share, each
 * defined once, here, as an X-macro: a table is a list of rows X(...) that
 * a user expands with its own X. The shader embedder (src/gl/embed_shaders.py)
 * reads this file and emits the same tables as GLSL #defines (tables.glsl,
 * the first part of every shader stage) and the build-time check's
 * permutation list, so a row added here reaches both sides.
 *
 * The embedder parses the rows literally: keep one row per line, in the form
 * shown, with no macros inside the arguments.
 */
#ifndef DROPREF_DR_TABLES_H
#define DROPREF_DR_TABLES_H

/* The effects of docs/model.md §8 ("effect switches"), in bit order:
 * X(NAME, scene key, bit). C: the enum dr_effect (DR_EFFECT_<NAME> = 1 << bit)
 * and the scene's "effects" keys; GLSL: the permutation define
 * DR_EFFECT_<NAME>, 1 when the effect is on, 0 otherwise. */
#define DR_EFFECT_TABLE(X)                                                                     \
    X(FRONT_DIFFUSE, front_diffuse, 0)                                                         \
    X(FRONT_SPECULAR, front_specular, 1)                                                       \
    X(BACK_DIFFUSE, back_diffuse, 2)                                                           \
    X(BACK_SPECULAR, back_specular, 3)                                                         \
    X(LIGHT_REFRACTION, light_refraction, 4)                                                   \
    X(FRESNEL, fresnel, 5)                                                                     \
    X(ABSORPTION, absorption, 6)                                                               \
    X(ENV_REFLECTION, env_reflection, 7)                                                       \
    X(ENV_REFRACTION, env_refraction, 8)

/* The term layers of an image (docs/model.md §8–§9), in their channel order:
 * X(NAME, layer name). C: DR_TERM_<NAME> = row index, the EXR layer names;
 * GLSL: DR_TERM_<NAME> = the same index. "background" is last: it is not a
 * droplet term but what lies behind the droplet layers. */
#define DR_TERM_TABLE(X)                                                                       \
    X(FRONT_DIFFUSE, front_diffuse)                                                            \
    X(FRONT_SPECULAR, front_specular)                                                          \
    X(BACK_DIFFUSE, back_diffuse)                                                              \
    X(BACK_SPECULAR, back_specular)                                                            \
    X(ENV_REFLECTION, env_reflection)                                                          \
    X(ENV_REFRACTION, env_refraction)                                                          \
    X(BACKGROUND, background)

/* Mathematical constants, one per line as "#define DR_<NAME> <literal>":
 * C reads them as double literals, the embedder writes each as a GLSL
 * const float of the same name. */
#define DR_PI 3.14159265358979323846264338327950288
#define DR_TWO_PI 6.28318530717958647692528676655900577
#define DR_HALF_PI 1.57079632679489661923132169163975144
#define DR_INV_PI 0.31830988618379067153776752674502872

/* Limits: X(NAME, value). C: DR_<NAME>; GLSL: DR_<NAME>. */
#define DR_LIMIT_TABLE(X)                                                                      \
    X(MAX_LAYERS, 256)                                                                         \
    X(GL_MAX_LAYERS, 32)                                                                       \
    X(ENTRY_MAX_PATHS, 4)                                                                      \
    X(ENTRY_EXACT, -1)                                                                         \
    X(GL_ID_EXACT_LIMIT, 16777216)                                                             \
    X(GL_FOOTPRINT_LIMIT, 65536)                                                               \
    X(CONNECTION_MAX_PATHS, 12)                                                                \
    X(PHYSICAL_MAX_ORDERS, 8)
/* MAX_LAYERS          depth-peeling layers K a scene may ask for (model)
 * GL_MAX_LAYERS       layers the GL path peels at most
 * ENTRY_MAX_PATHS     room for the refracted light paths of one point (the
 *                     geometry allows 3; one spare keeps bounds simple)
 * ENTRY_EXACT         "iterations" value of the entry solve: Newton on the
 *                     residual to convergence (docs/model.md §6)
 * GL_ID_EXACT_LIMIT   droplet indices the GL path's float id target holds
 *                     exactly (2^24)
 * GL_FOOTPRINT_LIMIT  projected bounding boxes (pixels) up to which cascade
 *                     culling tests a droplet's footprint; larger ones are
 *                     kept untested (docs/model.md §12)
 * CONNECTION_MAX_PATHS room for the paths of one order from a directional
 *                     light through one sphere to one point (model.md §13)
 * PHYSICAL_MAX_ORDERS the most internal-reflection orders an exact sun
 *                     connection solves (model.md §13) */

enum {
#define DR_LIMIT_ROW(NAME, value) DR_##NAME = (value),
    DR_LIMIT_TABLE(DR_LIMIT_ROW)
#undef DR_LIMIT_ROW
};

/* The GL path's colour targets of one droplet layer (droplet.frag's outputs,
 * read back by src/gl): X(NAME, index, ALPHA). Target <NAME> holds the term
 * <NAME> in .rgb (NORMAL: the world outer normal), and ALPHA in .a: TAU_R,
 * TAU_G, TAU_B the droplet's transmittance τ, VIEW_DEPTH the view depth of
 * the surface drawn, DROPLET_INDEX its index in the scene, COVERED 1 where a
 * droplet was drawn, ONE 1. C and GLSL: PL_TARGET_<NAME> = index and
 * PL_ALPHA_<ALPHA> = the index of the target whose .a holds it; GLSL uses
 * them as the output locations. */
#define DR_GL_TARGET_TABLE(X)                                                                  \
    X(FRONT_DIFFUSE, 0, TAU_R)                                                                 \
    X(FRONT_SPECULAR, 1, TAU_G)                                                                \
    X(BACK_DIFFUSE, 2, TAU_B)                                                                  \
    X(BACK_SPECULAR, 3, VIEW_DEPTH)                                                            \
    X(ENV_REFLECTION, 4, DROPLET_INDEX)                                                        \
    X(ENV_REFRACTION, 5, COVERED)                                                              \
    X(NORMAL, 6, ONE)

#endif
