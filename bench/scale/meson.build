# One render over MPI ranks (bench_scale.c says how to run it); built only
# with -Dmpi=enabled.
executable('bench_scale', 'bench_scale.c',
  include_directories : inc,
  dependencies : [dropref_mpi_dep, libm])
