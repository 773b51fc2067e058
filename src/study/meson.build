# The engines under the commands: sweeps and the merge of their results,
# validation against measurements, the semi-active bound (Ipopt), the run report, plots and program
# output.  No option parsing and no terminal: the commands in src/app are
# their front ends.
study_src = files(
  'bound.c',
  'boundlane.c',
  'merge.c',
  'merge_plot.c',
  'output.c',
  'plot.c',
  'plotfig.c',
  'report.c',
  'sweep.c',
  'validation.c',
  'calib.c',
  'modelsel.c',
  'grade.c',
)

study_lib = static_library('cablab_study', study_src,
  dependencies : [core_dep, io_dep, lua_layer_dep, ipopt_dep, threads_dep])
study_dep = declare_dependency(link_with : study_lib,
  include_directories : include_directories('.'),
  dependencies : [core_dep, io_dep, lua_layer_dep, ipopt_dep, threads_dep])
