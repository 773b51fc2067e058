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
  'test_contain_filter',
]
# The timeout is a backstop for a hang, not a bound on speed:
# test_controllers runs the paper scenarios in full, about 11 s of CPU, ten
# times that under the sanitizers, and more on a machine running other jobs.
foreach t : lua_tests
  exe = executable(t, t + '.c', 'testutil.c', dependencies : [lua_layer_dep])
  test(t, exe, timeout : 600, workdir : meson.project_source_root(), suite : 'lua')
endforeach

# The TUI through tmux, as `cablab tui` (each script skips with 77 when
# tmux is missing).  Alone on a quiet machine the longest (test_tui_hang,
# test_tui_kill, test_tui_replay) take 20-26 s; 180 s leaves room for a
# loaded one (test_tui_kill took over 60 s beside a sanitizer build).
tui_tests = ['test_tui', 'test_tui_screen', 'test_tui_reload', 'test_tui_same', 'test_tui_hang', 'test_tui_leak', 'test_tui_small', 'test_tui_kill', 'test_tui_replay']
foreach t : tui_tests
  test(t, find_program(t + '.sh'),
    args : [meson.project_source_root(), cablab_exe, 'tui'],
    depends : cablab_exe, timeout : 180, is_parallel : false, suite : 'tui')
endforeach

# The option parser every command reads its command line with
# (src/app/cli.c), on its own: each kind of option and each mistake.
test('test_cli_parse', executable('test_cli_parse', 'test_cli_parse.c', 'testutil.c', '../src/app/cli.c',
    include_directories : include_directories('../src/app'), dependencies : [core_dep]),
  suite : 'cli')

# An interrupted run leaves no half-written output file.
test('test_atomic', find_program('test_atomic.sh'),
  args : [meson.project_source_root(), cablab_exe],
  depends : cablab_exe, timeout : 60, suite : 'cli')
# The shell tests of the real program, run from the source root: name,
# script, suite, timeout [s] and the arguments after the program.
program_tests = [
  # scripts that would spend more than a run may: each ends within 5 s
  ['test_limits', 'test_limits.sh', 'cli', 90, []],
  # the key paths of a result in run --json, cablab.run and docs/cli.md
  ['test_schema', 'test_schema.sh', 'cli', 60, []],
  # bad input as a user would give it: exit status, one line on stderr,
  # nothing on stdout; JSON that parses; --help everywhere
  ['test_cli', 'test_cli.sh', 'cli', 120, []],
  # tune against several references and roads: each axis's reference
  # figure is the lowest of theirs, the RMS over the roads, as run --json
  # measures them; --iso adds the weighted axes; bad options are refused
  ['test_tune', 'test_tune.sh', 'cli', 120, []],
  # bound and run --bound: the lane, its solve and shares in JSON and the
  # table; bad options and actuators it cannot model refused
  ['test_bound_cli', 'test_bound.sh', 'cli', 240, []],
  # what run writes for a spreadsheet: --csv --units and --rate, and a
  # program's cablab.output rows through --out
  ['test_output', 'test_output.sh', 'cli', 120, []],
  # hostile scenarios and plugins: every attack ends within 5 s with exit
  # status 2 or 3 and a message naming the limit
  ['test_hostile_run', 'test_hostile.sh', 'cli', 240, []],
  # the second layer: a step that hangs in C, the run's process killed,
  # a caught CPU limit, --max-output, module caches, escaped names,
  # outputs that are inputs
  ['test_contain', 'test_contain.sh', 'cli', 240, []],
  # the same layer for psd, tune, frf, bound, validate and calibrate: a
  # hang in C and a SIGKILL end in exit 3 and no output, and the contained
  # results equal --trust's
  ['test_contain_cmds', 'test_contain_cmds.sh', 'cli', 300, []],
  # file names, arguments and a program's rows reach a terminal escaped
  ['test_termguard', 'test_termguard.sh', 'cli', 60, []],
  # cablab grade on the submissions of tests/grade: verdicts, a class folder
  ['test_grade', 'test_grade.sh', 'cli', 600, []],
  # validate and calibrate against the physics (coherence, sensor) and the
  # shipped calibrated set; test_calibrate redoes that set's fit by the
  # plain command, on disjoint roads, and a poor fit (several minutes)
  ['test_validate', 'test_validate.sh', 'validate', 300, []],
  ['test_calibrate', 'test_calibrate.sh', 'validate', 1200, []],
  # every shipped controller below passive on the band and weighted axes
  ['test_paper_ride', 'test_paper_ride.sh', 'cli', 600, []],
  # validate --report: the model selection chooses by its stated criterion
  ['test_model_selection', 'test_model_selection.sh', 'validate', 600, []],
  # grids of variants: sweeps, shards and merge (docs/batch.md), and the
  # GNU parallel path (skipped without parallel).  The speed-up of -j 2 is
  # a measurement, not a test (a loaded machine decides a timed test): run
  # `tests/test_sweep.sh build/src/app/cablab speed` on a quiet machine.
  ['test_sweep', 'test_sweep.sh', 'cli', 180, []],
  ['test_sweep_parallel', 'test_sweep.sh', 'cli', 180, ['parallel']],
]
foreach t : program_tests
  test(t[0], find_program(t[1]), args : [cablab_exe] + t[4], depends : cablab_exe, timeout : t[3],
    workdir : meson.project_source_root(), suite : t[2])
endforeach

# The Slurm job array of docs/batch.md, as written and scaled down, on a
# one-node cluster the test starts and stops itself (munged, slurmctld,
# slurmd of Debian's munge and slurm-wlm; skipped without slurmctld): the
# merged CSV is the -j 2 run's, and a failed task's variants are named.
test('test_slurm', find_program('test_slurm.sh'), args : [cablab_exe], depends : cablab_exe, timeout : 600,
  workdir : meson.project_source_root(), suite : 'slurm')

# docs/cli.md holds every command's current --help (tools/cli_help.py
# --write brings it up to date).
test('test_help_docs', find_program('python3'),
  args : [files('../tools/cli_help.py'), cablab_exe, '--check'], depends : cablab_exe,
  workdir : meson.project_source_root(), suite : 'cli')

# Figures (gnuplot), frequency responses and labs, through the real program.
python3 = find_program('python3')
# The sources keep the layers their meson.build files state, and no two
# units (a file with its header) depend on each other, by an include or a
# call, round a circle.
test('test_layers', python3, args : [files('test_layers.py'), meson.project_source_root() / 'src'], suite : 'lua')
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
# The README's install into ~/.local as a user with no root (made by the
# test), then every example of the man page; its own suite, as the
# sanitizer run leaves it out (it tests the recipe; it builds a copy).
test('test_install_user', find_program('test_install_user.sh'), args : [meson.project_source_root()],
  timeout : 900, suite : 'install')
# docs/lua-api.md: every example runs, every schema field is documented.
test('test_lua_api', python3, args : [files('test_lua_api.py'), cablab_exe],
  depends : cablab_exe, timeout : 180, workdir : meson.project_source_root(), suite : 'plots',
  is_parallel : false)
test('test_lua_api_fields', executable('test_lua_api_fields', 'test_lua_api_fields.c', 'testutil.c',
    dependencies : [core_dep]),
  workdir : meson.project_source_root(), suite : 'plots')

# The study engines (src/study) and the JSON reader they read sweeps with,
# each on its own: merge statistics on hand-made lines, sweep grids and
# shards, validation's band-passed RMS.
study_tests = [
  'test_jsonread',
  'test_merge',
  'test_sweep_grid',
  'test_validation',
  'test_bound',
  'test_road_kind',
  'test_output_rows',
  'test_plot_text',
]
foreach t : study_tests
  exe = executable(t, t + '.c', 'testutil.c', dependencies : [study_dep])
  test(t, exe, timeout : 60, suite : 'study')
endforeach
# The bound on a short window of each paper road, from the source root
# where the scenarios and plugins are: below every shipped controller,
# replayed as predicted, inside the band.
test('test_bound_roads', executable('test_bound_roads', 'test_bound_roads.c', 'testutil.c',
    dependencies : [study_dep]),
  timeout : 300, workdir : meson.project_source_root(), suite : 'study')
# The MPC's shared linearisations ride as every-solve ones on the paper
# scenarios in full (about 5 s of CPU).
test('test_mpc_ride', executable('test_mpc_ride', 'test_mpc_ride.c', 'testutil.c', dependencies : [study_dep]),
  timeout : 300, workdir : meson.project_source_root(), suite : 'study')
# The metrics schema's rules, and the TUI's and merge's that lean on them
# (table.h for its row count alone).
test('test_schema_rules', executable('test_schema_rules', 'test_schema_rules.c', 'testutil.c',
    include_directories : include_directories('../src/tui'), dependencies : [study_dep]),
  suite : 'study')
# merge's table: 100 columns with nine controllers, units, an interval's digits
test('test_merge_table', python3, args : [files('test_merge_table.py'), cablab_exe],
  depends : cablab_exe, workdir : meson.project_source_root(), timeout : 120, suite : 'study')
# the progress line on a pseudo-terminal, and nothing through a pipe
test('test_progress', python3, args : [files('test_progress.py'), cablab_exe],
  depends : cablab_exe, workdir : meson.project_source_root(), timeout : 180, suite : 'cli')
# merge refuses /dev/zero and lines beyond its limit in bounded memory
test('test_merge_limits', python3, args : [files('test_merge_limits.py'), cablab_exe],
  depends : cablab_exe, timeout : 120, suite : 'study')
