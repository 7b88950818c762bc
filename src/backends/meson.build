# dr_render: the backend registry (registry.def, one line per backend) and
# the dispatch over the render set-up (src/render). backend_deps holds every
# backend's dependency, each appended by its own folder's meson.build.
# dropref_dep is every layer, for the CLI, the suite layer and the tests;
# dropref_layers_dep is every layer but the registry, for a test that builds
# the registry with test-only backends added (tests/backends).
backends_inc = include_directories('.')
backends_sources = files('registry.c', 'render.c')
backends_lib = static_library('dropref_backends',
  backends_sources,
  include_directories : [inc, base_inc],
  dependencies : backend_deps)
dropref_layers_dep = declare_dependency(include_directories : inc,
  dependencies : backend_deps + [compare_dep, vof_dep])
dropref_dep = declare_dependency(link_with : backends_lib,
  include_directories : inc,
  dependencies : backend_deps + [compare_dep, vof_dep])
