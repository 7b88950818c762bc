# The physical backend: droplets as exact dielectric spheres, path traced
# with exact sun connections (docs/model.md §13), one camera sample at a
# time on the CPU shell.
physical_lib = static_library('dropref_physical',
  'sun.c',
  'path_class.c',
  'connection_light.c',
  'camera_connection.c',
  'path_trace.c',
  'physical_backend.c',
  include_directories : [inc, base_inc],
  dependencies : [render_dep, trace_dep])
physical_dep = declare_dependency(link_with : physical_lib,
  include_directories : [inc, include_directories('.')],
  dependencies : [render_dep, trace_dep])
backend_deps += physical_dep
