# The Lua scripting layer: scenarios, the cablab module, Lua controllers,
# the sandbox.  Thin over the core; the app and the TUI use script.h.
lua_src = files(
  'sandbox.c',
  'lcablab.c',
  'luactrl.c',
  'script.c',
  'run.c',
  'sandbox_io.c',
  'sandbox_lib.c',
  'sandbox_match.c',
)

# plugins/ and lua/ are also looked for in the tree cablab was built from
lua_args = ['-DCABLAB_DATADIR="' + meson.project_source_root() + '"']

lua_lib = static_library('cablab_lua', lua_src,
  c_args : lua_args,
  dependencies : [core_dep, lua_dep])
lua_layer_dep = declare_dependency(link_with : lua_lib,
  include_directories : include_directories('.'),
  dependencies : [core_dep, lua_dep])
