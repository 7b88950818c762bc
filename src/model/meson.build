# The model backend: the double-precision reference of docs/model.md §8–§11
# (droplets traced as Embree user geometry in double, every term in its
# own layer), one sample at a time on the CPU shell.
model_lib = static_library('dropref_model',
  'droplet_layer.c',
  'opaque_shading.c',
  'view_ray.c',
  'model_backend.c',
  include_directories : [inc, base_inc],
  dependencies : [render_dep, trace_dep])
model_dep = declare_dependency(link_with : model_lib,
  include_directories : [inc, include_directories('.')],
  dependencies : [render_dep, trace_dep])
backend_deps += model_dep
