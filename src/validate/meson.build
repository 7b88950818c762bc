# Validation suites (dr_suite.h, docs/suite.md): the dropref-suite/1 parser,
# the backend table (suite_backends.c: the one file that maps a backend name
# to a render call) and running a case: render with two backends, compare,
# judge the limits (compare + render + gl + scene + jansson).
validate_lib = static_library('dropref_validate',
  'suite.c',
  'suite_parse.c',
  'suite_backends.c',
  'suite_run.c',
  include_directories : inc,
  dependencies : [dropref_dep, jansson_dep])
validate_dep = declare_dependency(link_with : validate_lib,
  include_directories : inc,
  dependencies : [dropref_dep, jansson_dep])
