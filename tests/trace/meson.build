# Tests of the trace layer, each against a brute-force reference written here
# (__float128 / long double ray–sphere and ray–triangle solves).
quadmath_trace = cc.find_library('quadmath', required : true)
threads_trace = dependency('threads')
fs_trace = import('fs')
foreach name : ['droplets', 'layers', 'silhouette', 'mesh', 'create', 'threads', 'reintersect']
  src = 'test_' + name + '.c'
  if fs_trace.exists(src)
    exe = executable('test_trace_' + name, src,
      include_directories : [inc, test_inc],
      dependencies : [trace_dep, quadmath_trace, threads_trace, libm])
    test('trace_' + name, exe, suite : 'trace', timeout : 120)
  endif
endforeach
