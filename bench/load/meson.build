# load bench: built with the project, run by hand (see bench_load.c).
executable('bench_load', 'bench_load.c',
  include_directories : inc,
  dependencies : [scene_dep, dependency('dl'), libm])
