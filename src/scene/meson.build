# The scene layer: JSON scene files (jansson), droplet sources, built-in and
# imported meshes (assimp), the camera's exact GL matrices.
assimp_dep = dependency('assimp')
scene_lib = static_library('dropref_scene',
  'camera.c',
  'droplet_lod.c',
  'sphere_bound.c',
  'scene_load.c',
  'scene_values.c',
  'parse_settings.c',
  'environment.c',
  'objects.c',
  'mesh_gen.c',
  'mesh_precheck.c',
  'mesh_import.c',
  'droplet_alloc.c',
  'droplets.c',
  'droplet_files.c',
  'droplets_vof.c',
  'frames.c',
  'splash.c',
  'hash.c',
  'scene.c',
  'demo.c',
  include_directories : inc,
  dependencies : [json_dep, assimp_dep, optics_dep, libm, vof_dep],
  link_with : base_lib)
scene_dep = declare_dependency(link_with : [scene_lib, base_lib],
  include_directories : inc, dependencies : [json_dep, assimp_dep, optics_dep, libm, vof_dep])
