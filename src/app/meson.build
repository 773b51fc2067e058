# The program: subcommands over the core, the Lua layer and the TUI.
app_src = files(
  'main.c',
  'cli.c',
  'cmd_modes.c',
  'cmd_road.c',
  'cmd_run.c',
  'cmd_tune.c',
  'cmd_validate.c',
  'report.c',
  'setup.c',
)
# Plugins, Lua helpers and scenarios are found beside the scenario, in the
# current directory, then here: the source tree the program was built from.
app_args = ['-DCABLAB_DATADIR="' + meson.project_source_root() + '"']
cablab_exe = executable('cablab', app_src,
  c_args : app_args,
  dependencies : [core_dep, lua_layer_dep, tui_dep],
  install : true)
