# Tests of the GL path. Each probes GL once at its start (gl_test_util.h):
# without a context that has what it needs (no EGL display, no GL 4.x) it
# exits 77 and meson reports SKIP, or, with DROPREF_REQUIRE_GL=1 (.ci/run),
# exits 1 and fails. Any failure after the probe is a failure. The golden
# suite (dropref validate) has no skip: a case it cannot render fails.
foreach name : ['optics', 'entry', 'lod', 'images', 'culling', 'environment', 'outline']
  exe = executable('test_gl_' + name, 'test_gl_' + name + '.c',
    include_directories : [inc, test_inc, include_directories('../../src/optics')],
    c_args : ['-DDROPREF_GL_TEST_DIR="' + meson.current_source_dir() + '"'],
    dependencies : [dropref_dep, libm])
  test('gl_' + name, exe, suite : 'gl', timeout : 120,
    workdir : meson.current_build_dir())
endforeach

# The pipeline's named formulas in GLSL against their C functions, in a
# compute shader: the geometry (camera ray, sphere front hit, droplet LOD
# level, sphere screen bound) and the shading (sky radiance, environment
# lookup, opaque shading, droplet layer).
foreach name : ['functions', 'shading']
  exe = executable('test_gl_pipeline_' + name, 'test_gl_pipeline_' + name + '.c',
    include_directories : [inc, test_inc, include_directories('../../src/trace')],
    c_args : ['-DDROPREF_GL_TEST_DIR="' + meson.current_source_dir() + '"'],
    dependencies : [dropref_dep, libm])
  test('gl_pipeline_' + name, exe, suite : 'gl', timeout : 120)
endforeach

# Peeling's early stop, the image size limit, the term sums at spp > 1 and
# the CLI's refusal of options the GL path lacks (argv[1]: dropref).
test_gl_pipeline = executable('test_gl_pipeline', 'test_gl_pipeline.c',
  include_directories : [inc, test_inc],
  dependencies : [dropref_dep, libm])
test('gl_pipeline', test_gl_pipeline, args : [dropref_exe],
  suite : 'gl', timeout : 120, workdir : meson.current_build_dir())

# The project's validation suite (golden/suite.json): the GL path against the
# oracle, scene by scene, with the thresholds the suite states and justifies.
test('golden_suite', dropref_exe,
  args : ['validate', meson.project_source_root() / 'golden' / 'suite.json'],
  suite : 'gl', timeout : 300)
