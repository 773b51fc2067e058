# The Lua scripting layer: scenarios, the cablab module, Lua controllers,
# the sandbox.  Thin over the core; the app and the TUI use script.h and
# run.h (the public faces; the other headers are the layer's own).  Listed
# from the bottom up: a file calls and includes only files listed before it
# (tests/test_layers.py holds the layer to it).
lua_src = files(
  'sandbox_io.c',      # source files, text for people
  'contain.c',         # the contained run's process
  'sandbox_budget.c',  # allocator, instruction budget, limits
  'sandbox_lib.c',     # charged string and table functions
  'sandbox_match.c',   # charged pattern matching
  'sandbox_env.c',     # the environment of a sandboxed chunk
  'linemap.c',         # the line each field of a table was written on
  'script_opts.c',     # a session's options
  'script_state.c',    # the Script behind a lua_State
  'lfields.c',         # tables to structs, input errors
  'luactrl.c',         # a Lua controller behind CtrlOps
  'loader.c',          # files, require, plugins, vehicle sets
  'runbuild.c',        # a Scenario into a Sim, run
  'lcablab.c',         # the cablab module
  'script.c',          # public: script.h
  'run.c',             # public: run.h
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
