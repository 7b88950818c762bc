# GL bench: built with the project, run by hand (see bench_gl.c). It uses the
# pipeline's internal geometry hook for the naive baseline, and the GL tests'
# gl_compare.h to measure each geometry's outline against the oracle.
executable('bench_gl', 'bench_gl.c',
  include_directories : [inc, include_directories('../../src/gl', '../../tests/gl')],
  dependencies : [dropref_dep, gl_dep, libm])
