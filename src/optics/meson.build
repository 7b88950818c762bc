# The optics core: pure formulas on doubles (libm and src/base only).

# The kernels: the formulas C and GLSL share, written once in the subset of
# both languages (kernels/lang.h). The .c files here include them (double);
# src/gl embeds them in this order, each after the ones it includes, as
# core parts of every shader stage (float).
optics_kernels = files(
  'kernels/lang.h',
  'kernels/fresnel.h',
  'kernels/refraction.h',
  'kernels/hemisphere.h',
  'kernels/lod.h',
  'kernels/root.h',
  'kernels/entry.h',
  'kernels/shading.h',
  'kernels/sphere.h',
)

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
  'root_solve.c',
  include_directories : inc,
  dependencies : [libm],
  link_with : base_lib)
optics_dep = declare_dependency(link_with : [optics_lib, base_lib],
  include_directories : inc, dependencies : [libm])
