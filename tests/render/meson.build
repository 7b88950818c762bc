# Tests of the model integrator: analytic pixels, coverage, effect switches,
# determinism, the golden images, and what it refuses before it renders
# (limits: it reads the result's layout, hence render_internal_inc).
foreach name : ['analytic', 'effects', 'golden', 'limits']
  exe = executable('test_render_' + name, 'test_render_' + name + '.c',
    include_directories : [inc, test_inc, render_internal_inc],
    dependencies : [render_dep, libm],
    c_args : ['-DDROPREF_SOURCE_ROOT="' + meson.project_source_root() + '"'])
  test('render_' + name, exe, suite : 'render', timeout : 300,
    workdir : meson.current_build_dir())
endforeach
