// common.glsl — what every stage needs before the optics kernels.
//
// The host puts "#version <V> core" (the context's GLSL version; the
// shaders need 4.00 only), the permutation defines and tables.glsl (the
// shared tables of include/dropref/dr_tables.h, generated at build time:
// effects, pipeline permutations — each 0 unless the host set it —, term
// indices, limits, target locations, constants) in front of this file, and
// the kernels of src/optics/kernels after it (src/gl/gl_shader.c), so every
// stage can test a permutation with #if and call a kernel.

// The kernels' language switch (src/optics/kernels/lang.h): real = float,
// vectors vec3, GLSL builtins.
#define DRK_GLSL 1

// float's machine epsilon (2^-23), the kernels' DRK_EPSILON.
const float DR_FLT_EPSILON = 1.1920928955078125e-7;

// Inverse trigonometry to float accuracy (Cephes asinf/atanf polynomials):
// GLSL leaves the precision of asin/acos/atan to the implementation (Mesa's
// are polynomials with errors near 1e-4); these are within a few ulp. The
// kernels' drk_asin, drk_acos, drk_atan.
float dr_asin(float x)
{
    float a = abs(x);
    float r;
    if (a > 0.5) {
        // asin(a) = π/2 − 2 asin(sqrt((1 − a)/2))
        float z = 0.5 * (1.0 - a);
        float s = sqrt(z);
        float p = ((((4.2163199048e-2 * z + 2.4181311049e-2) * z + 4.5470025998e-2) * z
                    + 7.4953002686e-2) * z + 1.6666752422e-1) * z;
        r = DR_HALF_PI - 2.0 * (s + s * p);
    } else {
        float z = a * a;
        float p = ((((4.2163199048e-2 * z + 2.4181311049e-2) * z + 4.5470025998e-2) * z
                    + 7.4953002686e-2) * z + 1.6666752422e-1) * z;
        r = a + a * p;
    }
    return x < 0.0 ? -r : r;
}

float dr_acos(float x)
{
    if (x > 0.5)
        return 2.0 * dr_asin(sqrt(0.5 * (1.0 - x)));
    if (x < -0.5)
        return DR_PI - 2.0 * dr_asin(sqrt(0.5 * (1.0 + x)));
    return DR_HALF_PI - dr_asin(x);
}

float dr_atan(float x)
{
    float a = abs(x);
    float y = 0.0;
    if (a > 2.414213562373095) {
        y = DR_HALF_PI;
        a = -1.0 / a;
    } else if (a > 0.4142135623730950) {
        y = 0.25 * DR_PI;
        a = (a - 1.0) / (a + 1.0);
    }
    float z = a * a;
    y += (((8.05374449538e-2 * z - 1.38776856032e-1) * z + 1.99777106478e-1) * z
          - 3.33329491539e-1) * z * a + a;
    return x < 0.0 ? -y : y;
}

// copysign(1, x), −0 included (the hemisphere frame needs the sign bit).
float dr_sign_bit_one(float x)
{
    return (floatBitsToUint(x) >> 31u) != 0u ? -1.0 : 1.0;
}
