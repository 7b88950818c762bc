# The ray-tracing layer: droplets as one Embree 3 user geometry intersected in
# double precision, opaque meshes as Embree triangle geometries.
# Embree 3 ships no pkg-config file: find the library directly.
embree = cc.find_library('embree3', required : true)
cc.has_header('embree3/rtcore.h', required : true)
trace_lib = static_library('dropref_trace',
  'frame.c',
  'sphere.c',
  'droplet_clusters.c',
  'droplet_geometry.c',
  'droplet_query.c',
  'mesh_geometry.c',
  'silhouette.c',
  'embree_status.c',
  'ray_refusals.c',
  'scene_commit.c',
  'tracer.c',
  include_directories : [inc, base_inc],
  dependencies : [embree, libm, dependency('threads')],
  link_with : base_lib)
trace_dep = declare_dependency(link_with : [trace_lib, base_lib],
  include_directories : inc, dependencies : [embree, libm])
