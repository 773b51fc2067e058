# Each test is one C file linked against the core; it prints what it checked and
# exits non-zero on a failed assertion.
core_tests = [
  'test_fields',
  'test_model',
  'test_json',
  'test_afile',
  'test_mpc',
  'test_sim',
  'test_iso2631',
  'test_metrics',
  'test_road',
  'test_qp',
  'test_fuzzy',
  'test_fuzzylite',
  'test_csv',
]
foreach t : core_tests
  exe = executable(t, t + '.c', 'testutil.c', dependencies : [core_dep])
  test(t, exe, timeout : 120)
endforeach

# Tests of the Lua layer; they run from the source root, where scenarios/,
# plugins/ and lua/ are.
lua_tests = [
  'test_script',
  'test_lua_sandbox',
  'test_lua_ctrl',
  'test_controllers',
]
foreach t : lua_tests
  exe = executable(t, t + '.c', 'testutil.c', dependencies : [lua_layer_dep])
  test(t, exe, timeout : 120, workdir : meson.project_source_root())
endforeach

# The TUI through tmux, as `cablab tui` (each script skips with 77 when
# tmux is missing).
tui_tests = ['test_tui', 'test_tui_screen', 'test_tui_reload', 'test_tui_hang']
foreach t : tui_tests
  test(t, find_program(t + '.sh'),
    args : [meson.project_source_root(), cablab_exe, 'tui'],
    depends : cablab_exe, timeout : 60, is_parallel : false)
endforeach

# An interrupted run leaves no half-written output file.
test('test_atomic', find_program('test_atomic.sh'),
  args : [meson.project_source_root(), cablab_exe],
  depends : cablab_exe, timeout : 60)
# The real program on bad input, as a user would give it: exit status, one
# line on stderr, nothing on stdout; JSON that parses; --help everywhere.
test('test_cli', find_program('test_cli.sh'),
  args : [cablab_exe], depends : cablab_exe, timeout : 120,
  workdir : meson.project_source_root())
