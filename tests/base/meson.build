test('float_rounding', executable('test_float_rounding', 'test_float_rounding.c',
  include_directories : [inc, test_inc]), suite : 'base')
