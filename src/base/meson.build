# base — status codes, error messages and the geometry rule every layer
# shares (libc and libm only).
base_lib = static_library('dropref_base', 'error.c', 'geometry_limits.c',
  include_directories : inc,
  dependencies : [libm])
base_dep = declare_dependency(link_with : base_lib, include_directories : inc,
  dependencies : [libm])
