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
    '-Wformat=2',
    '-Wundef',
  ]),
  '-D_POSIX_C_SOURCE=200809L',
  '-DDROPREF_VERSION="' + meson.project_version() + '"',
  language : 'c')
add_project_arguments('-ffp-contract=off', language : 'cpp')
# GCC's -Wdouble-promotion flags floats promoted inside arithmetic; clang's
# also flags every exact widening in an initialisation, which the __float128
# and long double references do on purpose: with clang it is left off.
if cc.get_id() == 'gcc'
  add_project_arguments('-Wdouble-promotion', language : 'c')
  # The basic-block (SLP) vectoriser of GCC 12.2 (Debian 12's) drops the
  # rounding of (double)(float)x when it pairs two of them in a struct copy:
  # the value stays the double. The GL references and the tracer's
  # conservative bounds depend on that rounding; off for every GCC until a
  # fixed one is checked (tests/base/test_float_rounding.c fails without).
  add_project_arguments('-fno-tree-slp-vectorize', language : ['c', 'cpp'])
endif

# AddressSanitizer intercepts C++ exceptions only when libstdc++ is loaded at
# start-up; the OpenImageIO module (C++, src/io/oiio_module.h) is opened
# later, by dlopen, into C programs. So sanitized programs load it first.
if get_option('b_sanitize').contains('address')
  add_project_link_arguments('-Wl,--push-state,--no-as-needed', '-lstdc++',
    '-Wl,--pop-state', language : 'c')
endif

# -Dfuzz=true: every file is instrumented for libFuzzer's coverage, and
# tests/fuzz builds one fuzzer per target (meson's b_sanitize has no
# "fuzzer" value, hence the option). clang only.
if get_option('fuzz')
  if cc.get_id() != 'clang'
    error('-Dfuzz=true needs clang: CC=clang CXX=clang++ meson setup ...')
  endif
  add_project_arguments('-fsanitize=fuzzer-no-link', language : ['c', 'cpp'])
  add_project_link_arguments('-fsanitize=fuzzer-no-link', language : ['c', 'cpp'])
endif

libm = cc.find_library('m', required : true)
inc = include_directories('include')

subdir('src')
# bench before tests: the report's page test depends on the bench programs
subdir('bench')
subdir('tests')
