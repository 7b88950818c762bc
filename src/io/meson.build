# The image layer: OpenEXR through its Core C API only (its ZIP chunks
# compressed by exr_zip.c), PNG previews through libpng, reading every other format through OpenImageIO behind one C++ file
# (oiio_bridge.cpp).
#
# dependency('OpenEXR') would link the whole C++ stack (OpenEXR, Util, Iex,
# IlmThread, Imath); the Core C API needs only libOpenEXRCore, so we take the
# include paths from pkg-config and link that one library when it is found.
openexr_full = dependency('OpenEXR', include_type : 'system')
openexr_core_lib = cc.find_library('OpenEXRCore',
  dirs : openexr_full.get_variable(pkgconfig : 'libdir', default_value : ''),
  required : false)
if openexr_core_lib.found()
  openexr_dep = [openexr_full.partial_dependency(compile_args : true,
                                                includes : true),
                 openexr_core_lib]
else
  openexr_dep = [openexr_full]
endif
oiio_dep = dependency('OpenImageIO', include_type : 'system')

# OpenImageIO lives in a module opened on first use (oiio_module.h says why):
# it carries its own copy of the small C file it needs.
# The module is loaded into C executables, which do not carry UBSan's C++
# runtime: clang's vptr check would leave it an undefined symbol.
oiio_cpp_args = []
if meson.get_compiler('cpp').get_id() == 'clang' and get_option('b_sanitize').contains('undefined')
  oiio_cpp_args += '-fno-sanitize=vptr'
endif
oiio_module = shared_module('dropref_oiio',
  'oiio_bridge.cpp', '../base/error.c',
  name_prefix : '',
  cpp_args : oiio_cpp_args,
  include_directories : inc,
  gnu_symbol_visibility : 'hidden',
  dependencies : [oiio_dep],
  install : true,
  install_dir : get_option('libdir') / 'dropref')
oiio_module_name = 'dropref_oiio.so'
dl_dep = dependency('dl')
png_dep = dependency('libpng')

io_inc = include_directories('.')
io_lib = static_library('dropref_io',
  'atomic_file.c',
  'output_path.c',
  'exr_common.c',
  'exr_write.c',
  'exr_zip.c',
  'exr_read.c',
  'image.c',
  'image_memory.c',
  'image_write.c',
  'exr_header_sizes.c',
  'oiio_loader.c',
  'png_write.c',
  include_directories : inc,
  c_args : [
    '-DDROPREF_OIIO_BUILD_PATH="' + meson.current_build_dir() / oiio_module_name + '"',
    '-DDROPREF_OIIO_INSTALL_PATH="' + get_option('prefix') / get_option('libdir') / 'dropref' / oiio_module_name + '"',
  ],
  dependencies : [openexr_dep, dl_dep, png_dep, zlib_dep],
  link_with : base_lib)
io_dep = declare_dependency(link_with : [io_lib, base_lib],
  include_directories : inc,
  dependencies : [openexr_dep, dl_dep, png_dep, zlib_dep, libm])
