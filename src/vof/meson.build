# The vof layer: VoF fields from CFD output (OpenFOAM cases, VTK legacy and
# XML files) and the rules that turn them into droplets. base, libm and zlib
# only: no Embree, no GL, no JSON.
zlib_dep = dependency('zlib')
vof_lib = static_library('dropref_vof',
  'vof_field.c',
  'vof_codec.c',
  'vof_foam_file.c',
  'vof_openfoam.c',
  'vof_vtk_legacy.c',
  'vof_vtk_xml.c',
  'vof_cells.c',
  'vof_read.c',
  'vof_extract.c',
  include_directories : inc,
  dependencies : [zlib_dep, libm],
  link_with : base_lib)
vof_dep = declare_dependency(link_with : [vof_lib, base_lib],
  include_directories : inc, dependencies : [zlib_dep, libm])
