# The conformance body over every backend of the registry (conformance.c),
# built with the registry's own backends and the test-only ones of
# test_registry.def: "flat" (a backend as a newcomer writes it: this folder's
# file and one line in test_registry.def) and "broken" (the negative
# control). The registry is compiled here once more with those added, so the
# library itself never lists them.
test_backends_lib = static_library('dropref_backends_with_test_ones',
  backends_sources, 'flat_backend.c', 'broken_backend.c',
  c_args : ['-DDROPREF_EXTRA_BACKENDS="test_registry.def"'],
  include_directories : [inc, base_inc, backends_inc, include_directories('.')],
  dependencies : backend_deps)
test_backend_conformance = executable('test_backend_conformance',
  'test_backend_conformance.c', 'conformance.c',
  include_directories : [inc, test_inc, include_directories('../gl')],
  link_with : test_backends_lib,
  dependencies : [dropref_layers_dep, libm])
test('backend_conformance', test_backend_conformance, suite : 'backends', timeout : 180)
