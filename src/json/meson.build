# json — strict, typed reading of JSON documents with located errors (the
# JSON path of every value, line and column of syntax errors), shared by the
# scene and suite parsers. base and jansson only; the optics core and the
# vof layer do not depend on it.
jansson_dep = dependency('jansson')
json_inc = include_directories('.')
json_lib = static_library('dropref_json', 'json_reader.c',
  include_directories : inc,
  dependencies : [jansson_dep, libm],
  link_with : base_lib)
json_dep = declare_dependency(link_with : [json_lib, base_lib],
  include_directories : [inc, json_inc], dependencies : [jansson_dep, libm])
