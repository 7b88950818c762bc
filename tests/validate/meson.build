# Tests of the suite layer (dr_suite.h): the dropref-suite/1 parser's
# errors, and cases run on the oracle against a brute-force diff (no GL).
test_suite_parse = executable('test_suite_parse', 'test_suite_parse.c',
  include_directories : [inc, test_inc],
  dependencies : [validate_dep])
test('suite_parse', test_suite_parse, args : [meson.project_source_root()],
  suite : 'validate', timeout : 60)

test_suite_run = executable('test_suite_run', 'test_suite_run.c',
  include_directories : [inc, test_inc],
  dependencies : [validate_dep, libm])
test('suite_run', test_suite_run, args : [meson.project_source_root()],
  suite : 'validate', timeout : 120)

test_suite_page = executable('test_suite_page', 'test_suite_page.c',
  include_directories : [inc, test_inc],
  dependencies : [validate_dep])
test('suite_page', test_suite_page, args : [meson.project_source_root()],
  suite : 'validate', timeout : 120)
