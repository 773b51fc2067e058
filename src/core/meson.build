# The simulation core: physics, roads, controllers, metrics. No Lua, no curses,
# no file formats (those are in src/io).
core_src = files(
  'fields.c',
  'fuzzy.c',
  'params.c',
  'element.c',
  'actuator.c',
  'model.c',
  'linear.c',
  'frf.c',
  'ctrl.c',
  'filter.c',
  'iso2631.c',
  'metrics.c',
  'scenario.c',
  'sim.c',
  'builtin.c',
  'alloc.c',
  'pid.c',
  'mpc.c',
  'mpc_block.c',
  'mpc_ltv.c',
  'lqr.c',
  'psd.c',
  'road.c',
  'qp.c',
)

core_lib = static_library('cablab_core', core_src,
  dependencies : [gsl_dep, m_dep])
# gsl_errors.c goes into every target that uses the core (see its comment)
core_gsl_errors = files('gsl_errors.c')
core_dep = declare_dependency(link_with : core_lib,
  sources : core_gsl_errors,
  include_directories : include_directories('.'),
  dependencies : [gsl_dep, m_dep])
