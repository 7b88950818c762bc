// common.glsl — helpers shared by every stage.
//
// The host puts "#version <V> core" (the context's GLSL version; the
// shaders need 4.00 only), the permutation defines and tables.glsl (the
// shared tables of include/dropref/dr_tables.h, generated at build time:
// effects, pipeline permutations — each 0 unless the host set it —, term
// indices, limits, target locations, constants) in front of this file
// (src/gl/gl_shader.c), so every stage can test a permutation with #if.

// float's machine epsilon (2^-23), for the convergence tests of optics.glsl.
const float DR_FLT_EPSILON = 1.1920928955078125e-7;

// sqrt(1 − x²) as sqrt((1 − x)(1 + x)), clamped at 0: accurate near |x| = 1.
float dr_sqrt_one_minus_sq(float x)
{
    float s = (1.0 - x) * (1.0 + x);
    return s > 0.0 ? sqrt(s) : 0.0;
}
