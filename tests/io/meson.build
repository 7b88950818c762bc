# tests of the io layer
io_tests = [
  'test_exr_roundtrip',
  'test_exr_errors',
  'test_png_linear',
  'test_image_declared_size',
]
# the ZIP chunk compressor's own parts (src/io/exr_zip.h, private)
exe = executable('test_exr_zip', 'test_exr_zip.c',
  include_directories : [inc, test_inc, include_directories('../../src/io')],
  dependencies : [io_dep])
test('test_exr_zip', exe, suite : 'io', timeout : 60)
# the header walk in front of OpenImageIO's EXR reader (private too)
exe = executable('test_exr_header_sizes', 'test_exr_header_sizes.c',
  include_directories : [inc, test_inc, include_directories('../../src/io')],
  dependencies : [io_dep])
test('test_exr_header_sizes', exe, suite : 'io', timeout : 60)

# test_image_declared_size measures which pages a failed read touches:
# meson's MALLOC_PERTURB_ would make glibc write every allocation.
foreach name : io_tests
  exe = executable(name, name + '.c',
    include_directories : [inc, test_inc],
    dependencies : [io_dep])
  test(name, exe, suite : 'io', timeout : 60,
    env : name == 'test_image_declared_size' ? ['MALLOC_PERTURB_=0'] : [])
endforeach

# Cross-check against OpenImageIO's own command-line tool when it is
# installed (Debian: openimageio-tools); the test reports a skip otherwise.
iinfo_prog = find_program('iinfo', required : false)
exe = executable('test_exr_iinfo', 'test_exr_iinfo.c',
  include_directories : [inc, test_inc],
  dependencies : [io_dep])
test('test_exr_iinfo', exe, suite : 'io', timeout : 60,
  args : iinfo_prog.found() ? [iinfo_prog.full_path()] : [])
