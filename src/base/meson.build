# base — status codes, error messages and the geometry rule every layer
# shares (libc and libm only).
# base_inc: its internal headers (base_clock.h), for the layers' own sources.
base_inc = include_directories('.')
base_lib = static_library('dropref_base', 'error.c', 'geometry_limits.c', 'base_clock.c',
  'base_nearest.c', 'base_progress.c', 'base_memory.c',
  include_directories : inc,
  dependencies : [libm])
base_dep = declare_dependency(link_with : base_lib, include_directories : inc,
  dependencies : [libm])
