# The comparison of a layered image with a reference: metrics per layer and
# mask, silhouette deviation, z-test, heatmap; the limits a comparison is
# held to (limits.c, the one threshold engine) and its JSON report
# (io + jansson + libm).
compare_lib = static_library('dropref_compare',
  'layers.c',
  'masks.c',
  'edt.c',
  'silhouette.c',
  'ztest.c',
  'compare.c',
  'heatmap_font.c',
  'heatmap.c',
  'limits.c',
  'json_file.c',
  'report_json.c',
  include_directories : inc,
  dependencies : [io_dep, jansson_dep, libm])
compare_dep = declare_dependency(link_with : compare_lib,
  include_directories : inc,
  dependencies : [io_dep, jansson_dep, libm])
