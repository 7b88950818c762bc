# The render set-up every backend goes through (docs/model.md §9–§11): the
# plan (render_plan.h), the result and its channels and metadata, the
# sampler, the environment lookup, the layer stack, the threaded rows. The
# headers backends include live in api/ (render_dep puts it on their path).
threads_dep = dependency('threads')
render_api_inc = include_directories('api')
render_lib = static_library('dropref_render',
  'backend_options.c',
  'render_plan.c',
  'render_rows.c',
  'render_tiles.c',
  'sampler.c',
  'environment.c',
  'environment_check.c',
  'env_sample.c',
  'image_budget.c',
  'layer_stack.c',
  'result.c',
  'result_finite.c',
  'render_tracer.c',
  'cpu_shell.c',
  'cpu_splat.c',
  'view_hits.c',
  include_directories : [inc, render_api_inc, base_inc, io_inc],
  dependencies : [optics_dep, scene_dep, io_dep, stats_dep, trace_dep, threads_dep])
render_dep = declare_dependency(link_with : render_lib,
  include_directories : [inc, render_api_inc],
  dependencies : [optics_dep, scene_dep, io_dep, stats_dep, trace_dep, threads_dep])
