# Tests of the model integrator: analytic pixels, coverage, effect switches,
# determinism, the golden images, what it refuses before it renders
# (limits: it builds a result through the render set-up's interface), and
# tiles (dr_tile_source).
foreach name : ['analytic', 'effects', 'golden', 'limits', 'tiles']
  exe = executable('test_render_' + name, 'test_render_' + name + '.c',
    include_directories : [inc, test_inc],
    dependencies : [dropref_dep, libm],
    c_args : ['-DDROPREF_SOURCE_ROOT="' + meson.project_source_root() + '"'])
  test('render_' + name, exe, suite : 'render', timeout : 300,
    workdir : meson.current_build_dir())
endforeach
