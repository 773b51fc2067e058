# The program: the subcommands, front ends over the study engines and the TUI.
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
  'cmd_fields.c',
  'cmd_calibrate.c',
  'val_cli.c',
  'val_report.c',
  'cmd_frf.c',
  'cmd_psd.c',
  'cmd_lab.c',
)
cablab_exe = executable('cablab', app_src,
  dependencies : [study_dep, tui_dep, threads_dep],
  install : true)
