project('dropref', ['c', 'cpp'],
  version : '0.1.0',
  license : 'MIT',
  meson_version : '>= 1.0',
  default_options : [
    'c_std=c11',
    'cpp_std=c++17',
    'warning_level=3',
    'buildtype=debugoptimized',
    'b_ndebug=if-release',
  ])

cc = meson.get_compiler('c')
fs = import('fs')

# The oracle's results must not depend on the compiler's mood: no contraction
# of a*b+c into fma, no fast-math anywhere.
add_project_arguments(
  cc.get_supported_arguments([
    '-ffp-contract=off',
    '-fno-fast-math',
    '-Wshadow',
    '-Wstrict-prototypes',
    '-Wmissing-prototypes',
    '-Wpointer-arith',
    '-Wcast-qual',
    '-Wwrite-strings',
    '-Wvla',
    '-Wdouble-promotion',
    '-Wformat=2',
    '-Wundef',
  ]),
  '-D_POSIX_C_SOURCE=200809L',
  '-DDROPREF_VERSION="' + meson.project_version() + '"',
  language : 'c')
add_project_arguments('-ffp-contract=off', language : 'cpp')

libm = cc.find_library('m', required : true)
inc = include_directories('include')

subdir('src')
subdir('tests')
subdir('bench')
