# libFuzzer targets: each feeds arbitrary bytes to one input parser of
# cablab under AddressSanitizer and UndefinedBehaviorSanitizer.  Built only
# with -Dfuzz=true and clang:
#   CC=clang meson setup build-fuzz -Dfuzz=true -Db_lundef=false
#   ninja -C build-fuzz && build-fuzz/fuzz/fuzz_csv fuzz/corpus/fuzz_csv
# The I/O helpers, the core and the Lua layer are compiled again here,
# instrumented, so that the fuzzer sees coverage inside them and not only in
# the small target.
if cc.get_id() != 'clang'
  error('-Dfuzz=true needs clang: CC=clang meson setup build-fuzz -Dfuzz=true -Db_lundef=false')
endif

# Any UB report aborts the run, so the fuzzer counts it as a crash.
fuzz_sanitize = ['-fsanitize=address,undefined', '-fno-sanitize-recover=all', '-fno-omit-frame-pointer']
fuzz_lib_args = fuzz_sanitize + ['-fsanitize=fuzzer-no-link']
fuzz_exe_args = fuzz_sanitize + ['-fsanitize=fuzzer']

fuzz_io_lib = static_library('fuzz_io', io_src,
  c_args : fuzz_lib_args, dependencies : [m_dep])
fuzz_io_dep = declare_dependency(link_with : fuzz_io_lib,
  include_directories : include_directories('../src/io'),
  dependencies : [m_dep])
fuzz_core_lib = static_library('fuzz_core', core_src,
  c_args : fuzz_lib_args, dependencies : [gsl_dep, m_dep])
fuzz_core_dep = declare_dependency(link_with : fuzz_core_lib,
  sources : core_gsl_errors,
  include_directories : include_directories('../src/core'),
  dependencies : [gsl_dep, m_dep])
fuzz_lua_lib = static_library('fuzz_lua', lua_src,
  c_args : fuzz_lib_args + lua_args,
  dependencies : [fuzz_core_dep, lua_dep, seccomp_dep])
fuzz_lua_dep = declare_dependency(link_with : fuzz_lua_lib,
  include_directories : include_directories('../src/lua'),
  dependencies : [fuzz_core_dep, lua_dep, seccomp_dep])

fuzz_targets = {
  'fuzz_set' : fuzz_core_dep,
  'fuzz_fields' : fuzz_core_dep,
  'fuzz_csv' : fuzz_io_dep,
  'fuzz_jsonread' : fuzz_io_dep,
  'fuzz_scenario' : fuzz_lua_dep,
}
foreach name, dep : fuzz_targets
  executable(name, name + '.c',
    c_args : fuzz_exe_args, link_args : fuzz_exe_args, dependencies : [dep])
endforeach
