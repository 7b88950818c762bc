# libdropref: every layer in one library, shared and static, with the public
# headers of include/dropref/ and a pkg-config file. The shared library exports exactly the functions
# those headers declare (a version script generated from them); the tests
# and the CLI link the layers' static libraries directly.
public_headers = files(
  '../../include/dropref/dr_atomic_file.h',
  '../../include/dropref/dr_backend.h',
  '../../include/dropref/dr_camera.h',
  '../../include/dropref/dr_compare.h',
  '../../include/dropref/dr_droplet_file.h',
  '../../include/dropref/dr_error.h',
  '../../include/dropref/dr_frames.h',
  '../../include/dropref/dr_geometry_limits.h',
  '../../include/dropref/dr_image.h',
  '../../include/dropref/dr_limits.h',
  '../../include/dropref/dr_optics.h',
  '../../include/dropref/dr_output_path.h',
  '../../include/dropref/dr_physical.h',
  '../../include/dropref/dr_progress.h',
  '../../include/dropref/dr_render.h',
  '../../include/dropref/dr_report.h',
  '../../include/dropref/dr_scene.h',
  '../../include/dropref/dr_stats.h',
  '../../include/dropref/dr_suite.h',
  '../../include/dropref/dr_tables.h',
  '../../include/dropref/dr_trace.h',
  '../../include/dropref/dr_types.h',
  '../../include/dropref/dr_vof.h',
)
install_headers(public_headers, subdir : 'dropref')

symbols_script = files('public_symbols.py')
version_script = custom_target('dropref_version_script',
  input : public_headers,
  output : 'dropref.map',
  command : [python3, symbols_script, '--out', '@OUTPUT@', '@INPUT@'],
  depend_files : symbols_script)

dropref_layers = [base_lib, optics_lib, vof_lib, json_lib, scene_lib, io_lib, stats_lib, trace_lib,
                  render_lib, model_lib, physical_lib, compare_lib, gl_lib, backends_lib,
                  validate_lib]
dropref_lib = both_libraries('dropref',
  link_whole : dropref_layers,
  link_args : ['-Wl,--version-script=' + version_script.full_path()],
  link_depends : version_script,
  dependencies : [libm, threads_dep, dl_dep, embree, openexr_dep, jansson_dep, assimp_dep,
                  epoxy_dep, egl_dep, zlib_dep, png_dep],
  version : meson.project_version(),
  install : true)

# Written out rather than derived from the dependencies: the library needs
# OpenEXR's Core library only (not the C++ stack its .pc names) and Embree 3,
# which has no pkg-config file.
pkg = import('pkgconfig')
pkg.generate(
  name : 'dropref',
  description : 'Reference renderer for liquid droplets drawn as spheres',
  version : meson.project_version(),
  libraries : ['-L${libdir}', '-ldropref'],
  requires_private : ['jansson', 'assimp', 'epoxy', 'egl', 'zlib', 'libpng'],
  libraries_private : ['-lOpenEXRCore', '-lembree3', '-ldl', '-lm', '-pthread'],
  filebase : 'dropref')
