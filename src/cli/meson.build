# cli — the `dropref` command. main.c dispatches the first word through a
# table; each command is one cli_NAME.c. Add a command's file to cli_sources
# and any library it needs to cli_deps.
cli_sources = files(
  'main.c',
  'cli_args.c',
  'cli_signals.c',
  'cli_json.c',
  'cli_optics.c',
  'cli_render.c',
  'cli_render_line.c',
  'cli_render_frame.c',
  'cli_render_report.c',
  'cli_backend_flags.c',
  'cli_backends.c',
  'cli_compare.c',
  'cli_validate.c',
  'cli_extract.c',
  'cli_frames.c',
  'cli_progress.c',
)
cli_deps = [dropref_dep, validate_dep, dependency('jansson')]
# `dropref render` over MPI ranks (cli_dist.h): the MPI layer when it is
# built, else a stand-in that refuses a launch of several processes.
if mpi_dep.found()
  cli_sources += files('cli_dist_mpi.c')
  cli_deps += dropref_mpi_dep
else
  cli_sources += files('cli_dist_local.c')
endif

dropref_exe = executable('dropref',
  cli_sources,
  include_directories : [inc, base_inc],
  dependencies : cli_deps,
  install : true)
