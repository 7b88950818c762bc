# Benchmarks: built with the project, never run by `meson test`. Each folder
# has a README-style header comment in its main source saying how to run it.
subdir('optics')
subdir('trace')
subdir('gl')
subdir('vof')
subdir('load')
if mpi_dep.found()
  subdir('scale')
endif
# The speed–accuracy report (bench/report, Python): its one compiled helper,
# exr_planes, hands it the pixels of an EXR through the library's reader.
subdir('speed_accuracy')
