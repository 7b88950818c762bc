# The scene layer: JSON scene files (jansson), droplet sources and droplet
# files (read and written: the writer's temporary file is io's
# dr_atomic_file), built-in and imported meshes (assimp), the camera's exact
# GL matrices.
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
  'droplet_csv.c',
  'droplet_f32.c',
  'droplet_write.c',
  'decimal_parse.c',
  'decimal_format.c',
  'droplets_vof.c',
  'frames.c',
  'splash.c',
  'hash.c',
  'scene.c',
  'demo.c',
  include_directories : [inc, base_inc],
  dependencies : [json_dep, assimp_dep, optics_dep, libm, vof_dep],
  link_with : [io_lib, base_lib])
scene_dep = declare_dependency(link_with : [scene_lib, io_lib, base_lib],
  include_directories : inc, dependencies : [json_dep, assimp_dep, optics_dep, libm, vof_dep])
