# Benchmarks: built with the project, never run by `meson test`. Each folder
# has a README-style header comment in its main source saying how to run it.
subdir('optics')
subdir('trace')
subdir('gl')
subdir('vof')
if mpi_dep.found()
  subdir('scale')
endif
