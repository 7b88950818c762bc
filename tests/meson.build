# One folder per layer under test, mirroring src/.
test_inc = include_directories('.')

# `meson test --setup sanitizers` (the ASan + UBSan build of .ci/run): leaks
# are detected, with the library leaks of tests/sanitizers/lsan.supp named
# and suppressed; the first UBSan report fails the test; timeouts tripled.
# A suppression matches only a fully unwound stack (the libraries have no
# frame pointers): the corpus replays, which reach those leaks, unwind fully
# by their own default (tests/fuzz/replay_main.c); the rest keep ASan's fast
# unwinder, which Mesa's shader compiler needs to finish in time.
add_test_setup('sanitizers',
  env : {
    'ASAN_OPTIONS' : 'detect_leaks=1:strict_string_checks=1',
    'LSAN_OPTIONS' : 'suppressions=' + meson.current_source_dir() / 'sanitizers' / 'lsan.supp' + ':print_suppressions=0',
    'UBSAN_OPTIONS' : 'halt_on_error=1:print_stacktrace=1',
  },
  timeout_multiplier : 3)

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
subdir('base')
subdir('optics')
subdir('cli')
subdir('json')
subdir('scene')
subdir('io')
subdir('stats')
subdir('trace')
subdir('render')
subdir('physical')
subdir('backends')
subdir('gl')
subdir('compare')
subdir('vof')
subdir('validate')
subdir('install')
if mpi_dep.found()
  subdir('mpi')
endif
subdir('fuzz')
subdir('page')
subdir('report')
