# Tests of a render over MPI ranks (src/mpi/, docs/scale.md); built only
# with -Dmpi=enabled. They run mpirun with more ranks than cores
# (--oversubscribe); as root OpenMPI needs the two variables below.
#
# The CPU backends whose renders over ranks must equal the single-process
# render bit for bit: a backend that renders through render_rows_run joins
# by its --backend name here (and in tests/render/test_render_tiles.c).
mpi_cpu_backends = ['model', 'physical']

mpirun = find_program('mpirun', required : true)
mpi_test_env = ['OMPI_ALLOW_RUN_AS_ROOT=1', 'OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1']
exr_bits_equal = executable('exr_bits_equal', 'exr_bits_equal.c',
  include_directories : inc,
  dependencies : [io_dep])
scenes = meson.current_source_dir() / 'scenes'

test('mpi_tiles', find_program('test_mpi_tiles.sh'),
  args : [dropref_exe, exr_bits_equal, scenes] + mpi_cpu_backends,
  env : mpi_test_env, suite : 'mpi', timeout : 240, is_parallel : false)

test('mpi_failure', find_program('test_mpi_failure.sh'),
  args : [dropref_exe, scenes],
  env : mpi_test_env, suite : 'mpi', timeout : 240, is_parallel : false)
