# Validation suites (dr_suite.h, docs/suite.md): the dropref-suite/1 parser,
# the backend table (suite_backends.c: the one file that maps a backend name
# to a render call), running a case: render with two backends, compare,
# judge the limits (compare + render + gl + scene + jansson), and the suite's
# HTML page (suite_page.c) with the style sheet and script every dropref page
# shares: page_assets.html, embedded here at build time and read by
# bench/report from the source tree.
page_assets_embedded = custom_target('suite_page_assets',
  input : 'page_assets.html',
  output : ['suite_page_assets.c', 'suite_page_assets.h'],
  command : [python3, files('embed_page_assets.py'),
             '--c', '@OUTPUT0@', '--h', '@OUTPUT1@', '@INPUT@'],
  depend_files : files('embed_page_assets.py'))

validate_lib = static_library('dropref_validate',
  'suite.c',
  'suite_parse.c',
  'suite_backends.c',
  'suite_run.c',
  'suite_page.c',
  page_assets_embedded,
  include_directories : [inc, include_directories('.')],
  dependencies : [dropref_dep, json_dep])
validate_dep = declare_dependency(link_with : validate_lib,
  include_directories : inc,
  dependencies : [dropref_dep, jansson_dep])
