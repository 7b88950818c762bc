# The model integrator (docs/model.md §8–§11): optics + trace + scene + io.
threads_dep = dependency('threads')
render_lib = static_library('dropref_render',
  'environment.c',
  'environment_check.c',
  'image_budget.c',
  'sampler.c',
  'droplet_model.c',
  'opaque.c',
  'layer_composite.c',
  'composite.c',
  'result.c',
  'result_finite.c',
  'render.c',
  include_directories : inc,
  dependencies : [optics_dep, scene_dep, io_dep, trace_dep, threads_dep])
render_dep = declare_dependency(link_with : render_lib,
  include_directories : inc,
  dependencies : [optics_dep, scene_dep, io_dep, trace_dep, threads_dep])

# The GL path (src/gl) fills a dr_render_result and composites its layers
# through the same code (result.h, layer_composite.h, droplet_model.h).
render_internal_inc = include_directories('.')
