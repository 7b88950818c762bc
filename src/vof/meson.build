# The vof layer: VoF fields from CFD output (OpenFOAM cases, VTK legacy and
# XML files) and the rules that turn them into droplets. base, libm and zlib
# only: no Embree, no GL, no JSON. The three readers share one way to load
# a file (vof_bytes.c), one tokenizer and error function (vof_text.c) and
# the codecs (vof_codec.c).
zlib_dep = dependency('zlib')
# vof_inc: the layer's internal headers, for its own tests.
vof_inc = include_directories('.')
vof_lib = static_library('dropref_vof',
  'vof_field.c',
  'vof_codec.c',
  'vof_bytes.c',
  'vof_text.c',
  'vof_foam_file.c',
  'vof_foam_lists.c',
  'vof_openfoam.c',
  'vof_openfoam_case.c',
  'vof_vtk_legacy_values.c',
  'vof_vtk_legacy_parse.c',
  'vof_vtk_legacy.c',
  'vof_xml_tokens.c',
  'vof_xml_array.c',
  'vof_vtk_xml.c',
  'vof_cells.c',
  'vof_read.c',
  'vof_extract.c',
  include_directories : inc,
  dependencies : [zlib_dep, libm],
  link_with : base_lib)
vof_dep = declare_dependency(link_with : [vof_lib, base_lib],
  include_directories : inc, dependencies : [zlib_dep, libm])
