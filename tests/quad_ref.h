/* quad_ref.h — __float128 and the libquadmath functions the references use,
 * with GCC or with clang.
 *
 * GCC ships <quadmath.h>. clang on x86-64 has the __float128 type but not
 * that header (it lives in GCC's private include directory), so the few
 * functions the tests call are declared here with libquadmath's own
 * prototypes, and tests/meson.build links the same libquadmath: the
 * reference keeps its 113-bit mantissa whichever compiler builds it. Where
 * the compiler has no __float128 at all, tests/meson.build does not build
 * these tests and reports them skipped instead.
 */
#ifndef DROPREF_TEST_QUAD_REF_H
#define DROPREF_TEST_QUAD_REF_H

#if defined(__has_include)
#if __has_include(<quadmath.h>)
#define DROPREF_HAVE_QUADMATH_H 1
#endif
#endif

#if defined(DROPREF_HAVE_QUADMATH_H)
#include <quadmath.h>
#elif defined(__SIZEOF_FLOAT128__)
__extension__ typedef __float128 quad_ref_t;
quad_ref_t acosq(quad_ref_t);
quad_ref_t asinq(quad_ref_t);
quad_ref_t atan2q(quad_ref_t, quad_ref_t);
quad_ref_t ceilq(quad_ref_t);
quad_ref_t cosq(quad_ref_t);
quad_ref_t expq(quad_ref_t);
quad_ref_t fabsq(quad_ref_t);
quad_ref_t fmaxq(quad_ref_t, quad_ref_t);
quad_ref_t powq(quad_ref_t, quad_ref_t);
quad_ref_t sinq(quad_ref_t);
quad_ref_t sqrtq(quad_ref_t);
#else
#error "__float128 is not available: tests/meson.build should not build this test"
#endif

#endif
