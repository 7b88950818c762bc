# vof bench: built with the project, run by hand (see bench_vof.c and
# openfoam_bench.sh).
executable('bench_vof', 'bench_vof.c',
  include_directories : inc,
  dependencies : [vof_dep, libm])
