// common.glsl — constants and permutation defaults shared by every stage.
//
// The host puts "#version <V> core" (the context's GLSL version; the
// shaders need 4.00 only) and the permutation defines in front of this file
// (src/gl/gl_shader.c); a define the host does not set is 0 here, so every
// stage can test it with #if.

#ifndef DR_EFFECT_FRONT_DIFFUSE
#define DR_EFFECT_FRONT_DIFFUSE 0
#endif
#ifndef DR_EFFECT_FRONT_SPECULAR
#define DR_EFFECT_FRONT_SPECULAR 0
#endif
#ifndef DR_EFFECT_BACK_DIFFUSE
#define DR_EFFECT_BACK_DIFFUSE 0
#endif
#ifndef DR_EFFECT_BACK_SPECULAR
#define DR_EFFECT_BACK_SPECULAR 0
#endif
#ifndef DR_EFFECT_ENV_REFLECTION
#define DR_EFFECT_ENV_REFLECTION 0
#endif
#ifndef DR_EFFECT_ENV_REFRACTION
#define DR_EFFECT_ENV_REFRACTION 0
#endif
#ifndef DR_EFFECT_LIGHT_REFRACTION
#define DR_EFFECT_LIGHT_REFRACTION 0
#endif
#ifndef DR_EFFECT_ABSORPTION
#define DR_EFFECT_ABSORPTION 0
#endif
#ifndef DR_EFFECT_FRESNEL
#define DR_EFFECT_FRESNEL 0
#endif

const float DR_PI = 3.14159265358979323846;
const float DR_TWO_PI = 6.28318530717958647692;
const float DR_HALF_PI = 1.57079632679489661923;
const float DR_INV_PI = 0.31830988618379067154;

// float's machine epsilon (2^-23), for the convergence tests of optics.glsl.
const float DR_FLT_EPSILON = 1.1920928955078125e-7;

// Matches the C constants DR_ENTRY_MAX_PATHS / DR_ENTRY_EXACT.
const int DR_ENTRY_MAX_PATHS = 4;
const int DR_ENTRY_EXACT = -1;

// sqrt(1 − x²) as sqrt((1 − x)(1 + x)), clamped at 0: accurate near |x| = 1.
float dr_sqrt_one_minus_sq(float x)
{
    float s = (1.0 - x) * (1.0 + x);
    return s > 0.0 ? sqrt(s) : 0.0;
}
