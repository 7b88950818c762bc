# exr_planes: EXR channels as raw float32 planes for bench/report.
exr_planes_exe = executable('exr_planes', 'exr_planes.c',
  include_directories : inc,
  dependencies : [io_dep])
