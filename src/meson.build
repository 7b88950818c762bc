# One folder per layer; each builds a static library the next layer links.
#   base     — status codes and error messages (libc only)
#   optics   — the analytic formulas of docs/model.md (libm only)
#   scene    — JSON scenes, droplet sources, meshes (jansson, assimp)
#   io       — images: OpenEXR (Core C API) and OpenImageIO (C++ bridge)
#   trace    — Embree scene: droplets as double-precision user geometry
#   render   — the model integrator
#   compare  — image comparison, the limits it is held to, its JSON report
#   gl       — the GL path: EGL + libepoxy, the paper's pipeline (OpenGL 4)
#   validate — suites: scenes rendered by two backends, compared, judged
#   cli      — the dropref command
subdir('base')
subdir('optics')
subdir('scene')
subdir('io')
subdir('trace')
subdir('render')
subdir('compare')
subdir('gl')
subdir('validate')
subdir('cli')
