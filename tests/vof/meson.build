# Tests of the vof layer: ground truth from the tests' own writers, the
# OpenFOAM 1912 fixtures in data/, bad input, and the replay of the fuzz
# corpus (tests/corpus/vof). Self-contained: nothing here needs OpenFOAM.
zlib_test_dep = dependency('zlib')
test_vof_truth = executable('test_vof_truth', 'test_vof_truth.c',
  include_directories : [inc, test_inc],
  dependencies : [vof_dep, zlib_test_dep, libm])
test('vof_truth', test_vof_truth, suite : 'vof', timeout : 120)
