# Tests of the GL path. Each needs an OpenGL context: without one (no EGL
# display, no GL 4.x) it exits 77 and meson reports SKIP.
#
# The list registers every test whose source exists, so adding a test is
# writing tests/gl/test_gl_<name>.c, adding <name> here and reconfiguring.
gl_test_names = [
  'optics',
  'images',
  'culling',
]
foreach name : gl_test_names
  src = 'test_gl_' + name + '.c'
  if fs.exists(src)
    exe = executable('test_gl_' + name, src,
      include_directories : [inc, test_inc, render_internal_inc],
      c_args : ['-DDROPREF_GL_TEST_DIR="' + meson.current_source_dir() + '"'],
      dependencies : [gl_dep, libm])
    test('gl_' + name, exe, suite : 'gl', timeout : 120,
      workdir : meson.current_build_dir())
  endif
endforeach

# The project's validation suite (golden/suite.json): the GL path against the
# oracle, scene by scene, with the thresholds the suite states and justifies.
test('golden_suite', dropref_exe,
  args : ['validate', meson.project_source_root() / 'golden' / 'suite.json'],
  suite : 'gl', timeout : 300)
