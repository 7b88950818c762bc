# trace bench: built with the project, run by hand (see bench_trace.c).
bench_trace_exe = executable('bench_trace', 'bench_trace.c',
  include_directories : inc,
  dependencies : [trace_dep, embree, libm])
