# Tests of the model integrator: analytic pixels, coverage, effect switches,
# determinism, the golden images, tiles (dr_tile_source).
foreach name : ['analytic', 'effects', 'golden', 'tiles']
  src = 'test_render_' + name + '.c'
  if fs.exists(src)
    exe = executable('test_render_' + name, src,
      include_directories : [inc, test_inc],
      dependencies : [dropref_dep, libm],
      c_args : ['-DDROPREF_SOURCE_ROOT="' + meson.project_source_root() + '"'])
    test('render_' + name, exe, suite : 'render', timeout : 300,
      workdir : meson.current_build_dir())
  endif
endforeach
