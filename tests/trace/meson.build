# Tests of the trace layer, each against a brute-force reference written here
# (__float128 / long double ray–sphere and ray–triangle solves; see
# tests/optics/meson.build for the __float128 guard).
threads_trace = dependency('threads')
foreach name : ['droplets', 'layers', 'silhouette', 'mesh', 'create', 'threads', 'reintersect']
  if have_float128
    exe = executable('test_trace_' + name, 'test_' + name + '.c',
      include_directories : [inc, test_inc],
      dependencies : [trace_dep, quadmath_dep, threads_trace, libm])
    test('trace_' + name, exe, suite : 'trace', timeout : 120)
  else
    test('trace_' + name, skip_without_float128, args : skip_float128_args,
      suite : 'trace')
  endif
endforeach

# The tracer's memory choices against the default tracer, bit for bit (no
# __float128: the default is the reference, held to one elsewhere).
test('trace_memory_choices', executable('test_trace_memory_choices', 'test_memory_choices.c',
    include_directories : [inc, test_inc],
    dependencies : [trace_dep, libm]),
  suite : 'trace', timeout : 120)

# Embree's valid float range (dr_geometry_limits.h) through the tracer's
# frame (an internal header, hence src/trace), the tracer, the loader and the
# model and physical backends; the reference is a brute-force double solve.
test('trace_embree_range', executable('test_trace_embree_range', 'test_embree_range.c',
    include_directories : [inc, test_inc, include_directories('../../src/trace')],
    dependencies : [dropref_dep, trace_dep, libm]),
  suite : 'trace', timeout : 120)

# The build's progress steps (dr_progress.h): order, thread, same answers.
test('trace_progress', executable('test_trace_progress', 'test_progress.c',
    include_directories : [inc, test_inc],
    dependencies : [trace_dep, threads_trace, libm]),
  suite : 'trace', timeout : 120)
