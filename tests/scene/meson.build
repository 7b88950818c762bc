# Tests of the scene layer. Each builds its own references (matrices from the
# GL man pages, analytic torus/box geometry, hand-written files).
foreach name : ['camera', 'parse', 'mesh', 'droplets', 'demo', 'light_radius']
  exe = executable('test_scene_' + name, 'test_' + name + '.c',
    include_directories : [inc, test_inc],
    dependencies : [scene_dep, libm])
  test('scene_' + name, exe, suite : 'scene', timeout : 60)
endforeach
