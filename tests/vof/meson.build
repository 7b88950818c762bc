# Tests of the vof layer: ground truth from the tests' own writers, the
# OpenFOAM 1912 fixtures in data/ and bad input (the fuzz corpus,
# tests/corpus/vof, is replayed by tests/fuzz's corpus_vof with the other
# targets' corpora). Self-contained: nothing here needs OpenFOAM.
zlib_test_dep = dependency('zlib')
test_vof_truth = executable('test_vof_truth', 'test_vof_truth.c',
  include_directories : [inc, test_inc],
  dependencies : [vof_dep, zlib_test_dep, libm])
test('vof_truth', test_vof_truth, suite : 'vof', timeout : 120)

# The OpenFOAM 1912 fixtures (data/regenerate made them).
test_vof_fixtures = executable('test_vof_fixtures', 'test_vof_fixtures.c',
  include_directories : [inc, test_inc],
  dependencies : [vof_dep, libm])
test('vof_fixtures', test_vof_fixtures,
  args : [meson.current_source_dir() / 'data'],
  suite : 'vof', timeout : 60)

# What the three readers share: the tokenizer's places and error function,
# the byte loader (gzip, budget), binary numbers (src/vof/vof_text.h).
test_vof_text = executable('test_vof_text', 'test_vof_text.c',
  include_directories : [inc, test_inc, vof_inc],
  dependencies : [vof_dep, zlib_test_dep, libm])
test('vof_text', test_vof_text, suite : 'vof', timeout : 60)
