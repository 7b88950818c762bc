# Tests of the JSON reader the scene and suite parsers share (src/json/).
test_json_reader = executable('test_json_reader', 'test_json_reader.c',
  include_directories : [inc, test_inc],
  dependencies : [json_dep, libm])
test('json_reader', test_json_reader, suite : ['json', 'scene', 'validate'], timeout : 60)
