# dr_stats: keys, kinds, merge and the JSON it writes (read back by jansson).
test('stats', executable('test_stats', 'test_stats.c',
    include_directories : [inc, test_inc],
    dependencies : [stats_dep, dependency('jansson')]),
  suite : 'stats', timeout : 60)
