# The program: subcommands over the core, the Lua layer and the TUI.
app_src = files(
  'main.c',
  'cli.c',
  'cmd_modes.c',
  'cmd_road.c',
)
cablab_exe = executable('cablab', app_src,
  dependencies : [core_dep],
  install : true)
