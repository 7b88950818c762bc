base_lib = static_library('dropref_base', 'error.c',
  include_directories : inc)
base_dep = declare_dependency(link_with : base_lib, include_directories : inc)
