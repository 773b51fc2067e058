# Each test is one C file linked against the core and the I/O helpers; it
# prints what it checked and exits non-zero on a failed assertion.  Suites
# by layer: meson test -C build --suite core (lua, tui, cli).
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
  'test_gsl',
]
foreach t : core_tests
  exe = executable(t, t + '.c', 'testutil.c', dependencies : [core_dep, io_dep])
  test(t, exe, timeout : 120, suite : 'core')
endforeach

# Tests of the Lua layer; they run from the source root, where scenarios/,
# plugins/ and lua/ are.
lua_tests = [
  'test_script',
  'test_lua_sandbox',
  'test_lua_ctrl',
  'test_controllers',
  'test_run',
  'test_hostile',
]
foreach t : lua_tests
  exe = executable(t, t + '.c', 'testutil.c', dependencies : [lua_layer_dep])
  test(t, exe, timeout : 120, workdir : meson.project_source_root(), suite : 'lua')
endforeach

# The TUI through tmux, as `cablab tui` (each script skips with 77 when
# tmux is missing).
tui_tests = ['test_tui', 'test_tui_screen', 'test_tui_reload', 'test_tui_same', 'test_tui_hang', 'test_tui_leak', 'test_tui_small']
foreach t : tui_tests
  test(t, find_program(t + '.sh'),
    args : [meson.project_source_root(), cablab_exe, 'tui'],
    depends : cablab_exe, timeout : 60, is_parallel : false, suite : 'tui')
endforeach

# An interrupted run leaves no half-written output file.
test('test_atomic', find_program('test_atomic.sh'),
  args : [meson.project_source_root(), cablab_exe],
  depends : cablab_exe, timeout : 60, suite : 'cli')
# Scripts that would spend more than a run may: each ends within 5 s.
test('test_limits', find_program('test_limits.sh'),
  args : [cablab_exe], depends : cablab_exe, timeout : 90, suite : 'cli')
# The key paths of a result in run --json, cablab.run and docs/cli.md.
test('test_schema', find_program('test_schema.sh'),
  args : [cablab_exe], depends : cablab_exe, timeout : 60,
  workdir : meson.project_source_root(), suite : 'cli')
# The real program on bad input, as a user would give it: exit status, one
# line on stderr, nothing on stdout; JSON that parses; --help everywhere.
test('test_cli', find_program('test_cli.sh'),
  args : [cablab_exe], depends : cablab_exe, timeout : 120,
  workdir : meson.project_source_root(), suite : 'cli')
# tune against several references: each axis's reference figure is the
# lowest of theirs, as run --json measures them; --iso adds the weighted
# axes against passive; a malformed --reference is refused.
test('test_tune', find_program('test_tune.sh'),
  args : [cablab_exe], depends : cablab_exe, timeout : 120,
  workdir : meson.project_source_root(), suite : 'cli')
# What run writes for a spreadsheet: --csv --units and --rate, and a
# program's cablab.output rows through --out.
test('test_output', find_program('test_output.sh'),
  args : [cablab_exe], depends : cablab_exe, timeout : 120,
  workdir : meson.project_source_root(), suite : 'cli')
# docs/cli.md holds every command's current --help (tools/cli_help.py
# --write brings it up to date).
test('test_help_docs', find_program('python3'),
  args : [files('../tools/cli_help.py'), cablab_exe, '--check'], depends : cablab_exe,
  workdir : meson.project_source_root(), suite : 'cli')
# Hostile scenarios and plugins through the real program: every attack ends
# within 5 s with exit status 2 or 3 and a message naming the limit.
test('test_hostile_run', find_program('test_hostile.sh'),
  args : [cablab_exe], depends : cablab_exe, timeout : 240,
  workdir : meson.project_source_root(), suite : 'cli')
# validate and calibrate against the physics (coherence, sensor) and the
# shipped calibrated set; test_calibrate redoes that set's fit from the
# spec's defaults (a minute or two).
test('test_validate', find_program('test_validate.sh'),
  args : [cablab_exe], depends : cablab_exe, timeout : 300,
  workdir : meson.project_source_root(), suite : 'validate')
test('test_calibrate', find_program('test_calibrate.sh'),
  args : [cablab_exe], depends : cablab_exe, timeout : 900,
  workdir : meson.project_source_root(), suite : 'validate')

# Figures (gnuplot), frequency responses and labs, through the real program.
python3 = find_program('python3')
# --plot on run, road, frf, psd and merge: PNG and SVG of the right size, not
# blank, one trace colour per controller.
test('test_plots', python3, args : [files('test_plots.py'), cablab_exe],
  depends : cablab_exe, timeout : 240, workdir : meson.project_source_root(), suite : 'plots',
  is_parallel : false)
# frf --json: the cab heave peak at the cab heave mode, unit transmissibility
# at low frequency.
test('test_frf', python3, args : [files('test_frf.py'), cablab_exe],
  depends : cablab_exe, timeout : 120, workdir : meson.project_source_root(), suite : 'plots')
# Every lab: its scenario runs, its answer key is computed (a changed
# parameter changes it), its handout asks every question of the key.
test('test_labs', python3, args : [files('test_labs.py'), cablab_exe],
  depends : cablab_exe, timeout : 300, workdir : meson.project_source_root(), suite : 'plots',
  is_parallel : false)
# meson install --destdir: binary, man page, data; the installed binary runs
# from elsewhere.
test('test_install', find_program('test_install.sh'),
  args : [meson.project_source_root(), meson.project_build_root()],
  depends : cablab_exe, timeout : 120, suite : 'cli')
# docs/lua-api.md: every example runs, every schema field is documented.
test('test_lua_api', python3, args : [files('test_lua_api.py'), cablab_exe],
  depends : cablab_exe, timeout : 180, workdir : meson.project_source_root(), suite : 'plots',
  is_parallel : false)
test('test_lua_api_fields', executable('test_lua_api_fields', 'test_lua_api_fields.c', 'testutil.c',
    dependencies : [core_dep]),
  workdir : meson.project_source_root(), suite : 'plots')
# Grids of variants: sweeps, shards and merge (docs/batch.md); the GNU
# parallel path (skipped without parallel).  The speed-up of -j 2 is a
# measurement, not a test (a loaded machine decides a timed test): run
# `tests/test_sweep.sh build/src/app/cablab speed` on a quiet machine.
test('test_sweep', find_program('test_sweep.sh'),
  args : [cablab_exe], depends : cablab_exe, timeout : 180,
  workdir : meson.project_source_root(), suite : 'cli')
test('test_sweep_parallel', find_program('test_sweep.sh'),
  args : [cablab_exe, 'parallel'], depends : cablab_exe, timeout : 180,
  workdir : meson.project_source_root(), suite : 'cli')
