# dr_render: the backend table over the render set-up (src/render), the
# model (src/model), the GL path (src/gl) and physics (src/physical).
# dropref_dep is every layer, for the CLI, the suite layer and the tests.
backends_lib = static_library('dropref_backends',
  'backends.c',
  include_directories : inc,
  dependencies : [model_dep, gl_dep, physical_dep])
dropref_dep = declare_dependency(link_with : backends_lib,
  include_directories : inc,
  dependencies : [model_dep, gl_dep, physical_dep, compare_dep, vof_dep])

