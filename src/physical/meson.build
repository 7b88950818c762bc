# The physical backend: droplets as exact dielectric spheres, path traced
# with exact sun connections (docs/model.md §13).
physical_inc = include_directories('.')
physical_lib = static_library('dropref_physical',
  'sun.c',
  'path_class.c',
  'connection_light.c',
  'path_trace.c',
  'physical_render.c',
  include_directories : [inc, base_inc],
  dependencies : [render_dep, trace_dep])
physical_dep = declare_dependency(link_with : physical_lib,
  include_directories : [inc, physical_inc],
  dependencies : [render_dep, trace_dep])
