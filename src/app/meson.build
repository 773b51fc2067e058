# The program: subcommands over the core, the Lua layer and the TUI.
app_src = files(
  'main.c',
  'cli.c',
  'cmd_modes.c',
  'cmd_road.c',
  'cmd_run.c',
  'cmd_merge.c',
  'cmd_tune.c',
  'cmd_fuzzy.c',
  'cmd_bench.c',
  'cmd_validate.c',
  'report.c',
  'sweep.c',
)
cablab_exe = executable('cablab', app_src,
  dependencies : [core_dep, io_dep, lua_layer_dep, tui_dep],
  install : true)
