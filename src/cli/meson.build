# cli — the `dropref` command. main.c dispatches the first word through a
# table; each command is one cli_NAME.c. Add a command's file to cli_sources
# and any library it needs to cli_deps.
cli_version_conf = configuration_data()
cli_version_conf.set_quoted('DROPREF_VERSION', meson.project_version())
cli_version_h = configure_file(output : 'cli_version.h',
  configuration : cli_version_conf)

cli_sources = files(
  'main.c',
  'cli_args.c',
  'cli_json.c',
  'cli_optics.c',
  'cli_render.c',
)
cli_deps = [optics_dep, render_dep, dependency('jansson')]

dropref_exe = executable('dropref',
  cli_sources, cli_version_h,
  include_directories : inc,
  dependencies : cli_deps,
  install : true)
