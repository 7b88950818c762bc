# The MPI layer (docs/scale.md): one render's tiles spread over the ranks,
# rank 0 running the queue and gathering. Built only with -Dmpi=enabled
# (or auto, when an MPI is found); then the CLI links it (cli_dist_mpi.c)
# and tests/mpi/ and bench/scale/ are built.
mpi_dep = dependency('mpi', language : 'c', required : get_option('mpi'))
if mpi_dep.found()
  mpi_inc = include_directories('.')
  mpi_lib = static_library('dropref_mpi',
    'mpi_wait.c',
    'mpi_agree.c',
    'mpi_tiles.c',
    include_directories : inc,
    dependencies : [mpi_dep, dropref_dep, render_dep])
  dropref_mpi_dep = declare_dependency(link_with : mpi_lib,
    include_directories : mpi_inc,
    dependencies : [mpi_dep, dropref_dep])
endif
