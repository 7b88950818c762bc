# One folder per layer under test, mirroring src/.
test_inc = include_directories('.')

# The __float128 references (tests/quad_ref.h): GCC and clang on x86-64 have
# the type; both link GCC's libquadmath. Elsewhere the tests that need it are
# registered as this skipping program, so a missing reference shows as SKIP.
quadmath_dep = cc.find_library('quadmath', required : false)
have_float128 = quadmath_dep.found() and cc.compiles(
  '__extension__ typedef __float128 q; q f(q x) { return x * x; }',
  name : '__float128')
if not have_float128
  skip_without_float128 = find_program('sh')
  skip_float128_args = ['-c', 'echo "this reference needs __float128 and libquadmath"; exit 77']
  warning('no __float128 or libquadmath: the optics and trace references are skipped')
endif
subdir('optics')
subdir('cli')
subdir('scene')
subdir('io')
subdir('trace')
subdir('render')
subdir('gl')
subdir('compare')
subdir('vof')
subdir('validate')
subdir('install')
subdir('page')
