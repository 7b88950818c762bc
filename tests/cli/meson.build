# tests of the cli layer: the dropref executable is run as a child process.
test_cli_optics = executable('test_cli_optics', 'test_cli_optics.c',
  include_directories : test_inc,
  dependencies : [optics_dep, dependency('jansson')])
test('cli_optics', test_cli_optics,
  args : [dropref_exe, meson.project_version()],
  suite : 'cli', timeout : 60)
