# The optics core: pure formulas on doubles (libm and src/base only).
optics_lib = static_library('dropref_optics',
  'lod.c',
  'hemisphere.c',
  'refraction.c',
  'fresnel.c',
  'entry.c',
  'connection.c',
  'connection_branches.c',
  'connection_direction.c',
  'pixel_measure.c',
  'shading.c',
  include_directories : inc,
  dependencies : [libm],
  link_with : base_lib)
optics_dep = declare_dependency(link_with : [optics_lib, base_lib],
  include_directories : inc, dependencies : [libm])
