# The live terminal workbench: charts, RMS table, keys, hot reload; the
# simulation runs on a worker thread (worker.c).
tui_src = files(
  'chart.c',
  'hist.c',
  'session.c',
  'table.c',
  'tui.c',
  'view.c',
  'worker.c',
)

tui_lib = static_library('cablab_tui', tui_src,
  dependencies : [core_dep, io_dep, lua_layer_dep, curses_dep, threads_dep])
tui_dep = declare_dependency(link_with : tui_lib,
  include_directories : include_directories('.'),
  dependencies : [core_dep, io_dep, lua_layer_dep, curses_dep, threads_dep])
