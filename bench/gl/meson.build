# GL bench: built with the project, run by hand (see bench_gl.c). It uses the
# pipeline's internal geometry hook for the naive baseline.
executable('bench_gl', 'bench_gl.c',
  include_directories : [inc, include_directories('../../src/gl')],
  dependencies : [gl_dep, libm])
