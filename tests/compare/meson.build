# Tests of the compare layer and of `dropref compare` / `dropref validate`.
test_compare_metrics = executable('test_compare_metrics', 'test_compare_metrics.c',
  include_directories : [inc, test_inc],
  dependencies : [compare_dep, libm])
test('compare_metrics', test_compare_metrics, suite : 'compare', timeout : 60)

test_cli_compare = executable('test_cli_compare', 'test_cli_compare.c',
  include_directories : [inc, test_inc],
  dependencies : [io_dep, dependency('jansson'), libm])
test('cli_compare', test_cli_compare,
  args : [dropref_exe, meson.project_source_root()],
  suite : 'compare', timeout : 120)

# The threshold engine (dr_limits.h) on hand-worked synthetic reports.
test_limits = executable('test_limits', 'test_limits.c',
  include_directories : [inc, test_inc],
  dependencies : [compare_dep, libm])
test('limits', test_limits, suite : 'compare', timeout : 60)
