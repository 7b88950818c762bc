# dr_stats (dr_stats.h): what a render cost and did as named numbers and
# texts, written out as JSON (jansson) through the atomic writer of src/io.
stats_lib = static_library('dropref_stats', 'stats.c', 'stats_json.c',
  include_directories : inc,
  dependencies : [io_dep, jansson_dep, libm])
stats_dep = declare_dependency(link_with : stats_lib, include_directories : inc,
  dependencies : [io_dep, jansson_dep, libm])
