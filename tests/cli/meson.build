# tests of the cli layer: the dropref executable is run as a child process.
# `dropref optics`: the LOD subcommands and the ray formulas against the C
# API field by field, and the usage errors, help and version.
foreach part : ['lod', 'rays', 'usage']
  exe = executable('test_cli_optics_' + part, 'test_cli_optics_' + part + '.c',
    include_directories : test_inc,
    dependencies : [optics_dep, dependency('jansson')])
  test('cli_optics_' + part, exe,
    args : part == 'usage' ? [dropref_exe, meson.project_version()] : [dropref_exe],
    suite : 'cli', timeout : 180)
endforeach

test_cli_render = executable('test_cli_render', 'test_cli_render.c',
  include_directories : [inc, test_inc],
  dependencies : [io_dep])
test('cli_render', test_cli_render,
  args : [dropref_exe, meson.project_source_root()],
  suite : 'cli', timeout : 60,
  workdir : meson.current_build_dir())

# The output path policy and signals during the write (argv[1]: dropref).
test_cli_outputs = executable('test_cli_outputs', 'test_cli_outputs.c',
  include_directories : [inc, test_inc],
  dependencies : [io_dep])
test('cli_outputs', test_cli_outputs, args : [dropref_exe],
  suite : 'cli', timeout : 300)

test_cli_extract = executable('test_cli_extract', 'test_cli_extract.c',
  include_directories : [inc, test_inc],
  dependencies : [vof_dep, scene_dep])
test('cli_extract', test_cli_extract,
  args : [dropref_exe, meson.project_source_root()],
  suite : 'cli', timeout : 60)

test_cli_frames = executable('test_cli_frames', 'test_cli_frames.c',
  include_directories : [inc, test_inc],
  dependencies : [io_dep])
test('cli_frames', test_cli_frames,
  args : [dropref_exe, mpi_dep.found() ? 'mpi' : 'no-mpi'],
  suite : 'cli', timeout : 60)

# The registry on the command line: `dropref backends --json`, the render
# flags made from it, `render --stats` (argv: dropref, the source root).
test_cli_backends = executable('test_cli_backends', 'test_cli_backends.c',
  include_directories : [inc, test_inc],
  dependencies : [dropref_dep, dependency('jansson')])
test('cli_backends', test_cli_backends,
  args : [dropref_exe, meson.project_source_root()],
  suite : 'cli', timeout : 60,
  workdir : meson.current_build_dir())

# What `dropref render` prints of the library's long steps (cli_progress.c).
test_cli_progress = executable('test_cli_progress', 'test_cli_progress.c',
  '../../src/cli/cli_progress.c',
  include_directories : [inc, test_inc, include_directories('../../src/cli')])
test('cli_progress', test_cli_progress, suite : 'cli', timeout : 30)
