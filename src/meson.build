# One folder per layer; each builds a static library the next layer links.
#   base   — status codes and error messages (libc only)
#   optics — the analytic formulas of docs/model.md (libm only)
#   scene  — JSON scenes, droplet sources, meshes (jansson, assimp)
#   io     — images: OpenEXR (Core C API) and OpenImageIO (C++ bridge)
#   trace  — Embree scene: droplets as double-precision user geometry
#   render — the render set-up every backend shares (plan, result, sampler,
#            environment lookup, layer stack, threaded rows)
#   model  — the model backend: the double-precision reference
#   physical — the physical backend: path-traced droplets, exact sun
#            connections (docs/model.md §13)
#   compare — image comparison (metrics, masks, z-test, heatmaps)
#   gl     — the GL backend: EGL + libepoxy, the paper's pipeline (OpenGL 4)
#   backends — dr_render: the backend table
#   cli    — the dropref command
subdir('base')
subdir('optics')
subdir('scene')
subdir('io')
subdir('trace')
subdir('render')
subdir('model')
subdir('physical')
subdir('compare')
subdir('gl')
subdir('backends')
subdir('cli')
