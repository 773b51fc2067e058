# The live terminal workbench: charts, RMS table, keys, hot reload; the
# simulation runs in a contained child process (worker.c, child.c).
tui_src = files(
  'chart.c',
  'child.c',
  'errlog.c',
  'export.c',
  'hist.c',
  'seqlock.c',
  'session.c',
  'snap.c',
  'table.c',
  'tui.c',
  'view.c',
  'worker.c',
)

tui_lib = static_library('cablab_tui', tui_src,
  dependencies : [core_dep, io_dep, lua_layer_dep, curses_dep])
tui_dep = declare_dependency(link_with : tui_lib,
  include_directories : include_directories('.'),
  dependencies : [core_dep, io_dep, lua_layer_dep, curses_dep])
