# One folder per layer; each builds a static library the next layer links.
#   base     — status codes and error messages (libc only)
#   optics   — the analytic formulas of docs/model.md (libm only)
#   vof      — VoF fields from CFD output and the droplet rules (zlib, libm)
#   io       — files written atomically; images: OpenEXR (Core C API) and
#              OpenImageIO (C++ bridge)
#   json     — strict JSON reading with located errors, for scenes and suites
#              (jansson)
#   scene    — JSON scenes, droplet sources and files, meshes (jansson, assimp)
#   trace    — Embree scene: droplets as double-precision user geometry
#   stats    — dr_stats: what a render cost and did, as data (JSON out)
#   render   — the render set-up every backend shares (plan, result, sampler,
#              environment lookup, layer stack, threaded rows, the CPU shell,
#              the backend interface backend.h)
#   model    — the model backend: the double-precision reference
#   physical — the physical backend: path-traced droplets, exact sun
#              connections (docs/model.md §13)
#   compare  — image comparison, the limits it is held to, its JSON report
#   gl       — the GL backend: EGL + libepoxy, the paper's pipeline (OpenGL 4)
#   backends — dr_render: the backend registry (registry.def) and dispatch
#   validate — suites: scenes rendered by two backends, compared, judged
#   library  — libdropref (shared, static), its headers and dropref.pc
#   mpi      — one render's tiles over MPI ranks (only with -Dmpi=enabled)
#   cli      — the dropref command
subdir('base')
subdir('optics')
subdir('vof')
subdir('json')
subdir('io')
subdir('scene')
subdir('stats')
subdir('trace')
subdir('render')
# Each backend's folder appends its dependency to backend_deps.
backend_deps = []
subdir('model')
subdir('physical')
subdir('compare')
subdir('gl')
subdir('backends')
subdir('validate')
subdir('library')
subdir('mpi')
subdir('cli')
