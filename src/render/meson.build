# The model integrator (docs/model.md §8–§11): optics + trace + scene + io.
threads_dep = dependency('threads')
render_lib = static_library('dropref_render',
  'environment.c',
  'sampler.c',
  'droplet_model.c',
  'opaque.c',
  'composite.c',
  'result.c',
  'render.c',
  include_directories : inc,
  c_args : ['-DDROPREF_VERSION="' + meson.project_version() + '"'],
  dependencies : [optics_dep, scene_dep, io_dep, trace_dep, threads_dep])
render_dep = declare_dependency(link_with : render_lib,
  include_directories : inc,
  dependencies : [optics_dep, scene_dep, io_dep, trace_dep, threads_dep])
