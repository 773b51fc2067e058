# The Lua scripting layer: scenarios, the cablab module, Lua controllers,
# the sandbox.  Thin over the core; the app and the TUI use script.h.
lua_src = files(
  'sandbox_budget.c',
  'sandbox_env.c',
  'contain.c',
  'lcablab.c',
  'luactrl.c',
  'script.c',
  'run.c',
  'sandbox_io.c',
  'sandbox_lib.c',
  'sandbox_match.c',
)

# The data (scenarios/, plugins/, lua/): where `meson install` puts them,
# found beside the installed binary (so a --destdir or moved prefix works);
# a binary still in this build tree uses the source tree it was built from.
cablab_datadir = get_option('datadir') / 'cablab'
bin_to_prefix = ''
foreach part : get_option('bindir').split('/')
  bin_to_prefix += '../'
endforeach
lua_args = [
  '-DCABLAB_DATADIR="' + get_option('prefix') / cablab_datadir + '"',
  '-DCABLAB_DATADIR_FROM_BIN="' + bin_to_prefix + cablab_datadir + '"',
  '-DCABLAB_SRCDIR="' + meson.project_source_root() + '"',
  '-DCABLAB_BUILDDIR="' + meson.project_build_root() + '"',
]

lua_lib = static_library('cablab_lua', lua_src,
  c_args : lua_args,
  dependencies : [core_dep, lua_dep, seccomp_dep])
lua_layer_dep = declare_dependency(link_with : lua_lib,
  include_directories : include_directories('.'),
  dependencies : [core_dep, lua_dep, seccomp_dep])
