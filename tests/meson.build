# One folder per layer under test, mirroring src/.
test_inc = include_directories('.')
subdir('optics')
subdir('cli')
subdir('scene')
subdir('io')
subdir('trace')
subdir('render')
