# Tests of the scene layer. Each builds its own references (matrices from the
# GL man pages, analytic torus/box geometry, hand-written files).
foreach name : ['camera', 'parse', 'mesh', 'droplets', 'droplet_file', 'droplet_read', 'demo', 'light_radius']
  exe = executable('test_scene_' + name, 'test_' + name + '.c',
    include_directories : [inc, test_inc],
    dependencies : [scene_dep, libm])
  test('scene_' + name, exe, suite : 'scene', timeout : 60)
endforeach

# Time series (docs/scene.md "Frames"); writes its VoF inputs with the vof
# tests' own writers.
test_scene_frames = executable('test_scene_frames', 'test_frames.c',
  include_directories : [inc, test_inc],
  dependencies : [scene_dep, dependency('zlib'), libm])
test('scene_frames', test_scene_frames, suite : 'scene', timeout : 60)

# The CSV's number parser and formatter (src/scene/decimal_*.c, private)
# against strtod and snprintf, bit for bit.
test_scene_decimal = executable('test_scene_decimal', 'test_decimal_parse.c',
  include_directories : [inc, test_inc, include_directories('../../src/scene')],
  dependencies : [scene_dep, libm])
test('scene_decimal', test_scene_decimal, suite : 'scene', timeout : 120)
