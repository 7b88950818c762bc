# optics bench: built with the project, run by hand (see bench_optics.c).
executable('bench_optics', 'bench_optics.c', 'bench_connection.c',
  include_directories : inc,
  dependencies : [optics_dep, libm])
