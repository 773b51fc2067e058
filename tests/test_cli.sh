#!/usr/bin/env bash
# test_cli.sh -- the real program on bad input, as a new user would try it
# (the command line and bad-input contract): each mistake must end with exit status 2 (bad input) or
# 3 (a script error), exactly one line on stderr that names the file, line
# or field, and nothing on stdout.  Also: every --json document parses
# whatever the scenario's name holds, and --help works for every command.
#
# usage: test_cli.sh CABLAB   (run from the source root, where scenarios/ is)
set -u
. "$(dirname "$0")/shlib.sh" "$@"


scenario() {  # scenario NAME LUA: a scenario file in the temp dir
    printf '%s\n' "$2" >"$tmp/$1.lua"
}

scenario syntax 'return cablab.scenario { road = { speed = 10 }'
scenario speed 'return cablab.scenario { road = { speed = -3 } }'
scenario class 'return cablab.scenario { road = { class = "Z" } }'
scenario dt 'return cablab.scenario { dt = 0.5 }'
scenario coarse 'return cablab.scenario { dt = 0.05 }'
printf 't,az\n0,1\n0.01,2\n0.02,1.2.3\n' >"$tmp/bad.csv"
printf 't,ax,ay,az_g\n0,1,2,3\n' >"$tmp/cols.csv"

expect 2 "missing.lua" -- run "$tmp/missing.lua"
expect 3 "syntax.lua:2:" -- run "$tmp/syntax.lua"
expect 2 "road.speed: -3 is out of range" -- run "$tmp/speed.lua"
expect 2 "road.class: \"Z\"" -- run "$tmp/class.lua"
expect 2 "dt: 0.5 is out of range" -- run "$tmp/dt.lua"
expect 2 "cannot resolve" -- run "$tmp/coarse.lua"
expect 2 "road.nope: unknown setting" -- run scenarios/paper_class_a.lua --set road.nope=1
expect 2 "did you mean road.speed?" -- run scenarios/paper_class_a.lua --set road.speeed=1
expect 2 "did you mean road.speed?" -- run scenarios/paper_class_a.lua --set rood.speed=1
expect 2 "no section \"rod\"; did you mean road?" -- fields rod
scenario prog 'cablab.run(cablab.scenario { duration = 1.5 })'
expect 2 "is a program (it runs cablab.run itself): --json and --csv apply to a scenario table" -- \
    run "$tmp/prog.lua" --json
expect 2 "give one of --class, --gq or --ruler-mm" -- road --class B --gq 1e-4 --speed 10 --duration 2 --psd
if "$cablab" road --class B --speed 10 --duration 2 --psd 2>&1 >/dev/null | grep -q "too short for the PSD"; then
    echo "ok  0  a short road record warns that its PSD means little"
else
    fail "road --psd on 20 m of road gave no warning"
fi
expect 2 "--param pid.kp takes 3 numbers" -- tune scenarios/paper_class_a.lua --controller pid --param pid.kp=6000,1500
expect 2 "--csv needs a value" -- run scenarios/paper_class_a.lua --csv
expect 2 "--set skyhook.c_skyy: unknown parameter of $(pwd -P)/plugins/skyhook.lua (did you mean c_sky?)" -- \
    run scenarios/paper_class_a.lua --set skyhook.c_skyy=1
expect 2 "road.speed: -3" -- run scenarios/paper_class_a.lua --set road.speed=-3
expect 2 "unknown option" -- run scenarios/paper_class_a.lua --jsn
expect 2 "--class: \"Z\"" -- road --class Z --speed 10 --duration 1 --csv "$tmp/road.csv"
[ -e "$tmp/road.csv" ] && fail "cablab road --class Z left a file behind"
expect 2 "road: --dt: \"x\": expects a number" -- road --class B --speed 10 --duration 1 --dt x --psd
expect 2 "road: --seed: \"1.5\": must be a whole number" -- road --class B --speed 10 --duration 1 --seed 1.5 --psd
expect 2 "bad.csv:4: column 2: \"1.2.3\" is not a number" -- \
    validate --measured "$tmp/bad.csv" --speed 20 --gq 20e-6
expect 2 "cols.csv:1: no column \"az\"; columns are: t, ax, ay, az_g" -- \
    validate --measured "$tmp/cols.csv" --speed 20 --gq 20e-6 --column az
expect 2 "none.csv: cannot open" -- validate --measured "$tmp/none.csv" --speed 20 --gq 20e-6
expect 2 "--speed: -3" -- validate --measured docs/examples/measured_20kmh.csv --speed -3 --gq 20e-6
expect 2 "--gq G or --ruler-mm D" -- validate --measured docs/examples/measured_20kmh.csv --speed 20
expect 2 "--gq G or --ruler-mm D" -- \
    validate --measured docs/examples/measured_20kmh.csv --speed 20 --gq 20e-6 --ruler-mm 3
expect 2 "unknown command \"frobnicate\" (try" -- frobnicate
# the nearest names of the one command table and each option table
expect 2 "unknown command \"rn\"; did you mean run?" -- rn
expect 2 "unknown command \"Merge\"; did you mean merge?" -- Merge
expect 2 "unknown option \"--jsn\"; did you mean --json?" -- run scenarios/paper_class_a.lua --jsn
expect 2 "unknown option \"--sed\"; did you mean --set?" -- run scenarios/paper_class_a.lua --sed 2
expect 2 "unknown option \"--ref\"; did you mean --reference?" -- tune scenarios/paper_class_a.lua --ref pid
# a message names only what is missing
expect 2 "road: nothing to write: add --csv FILE, --psd or --plot FILE" -- road --class B --speed 5 --duration 60
expect 2 "road: add --duration T" -- road --class B --speed 5 --psd
expect 2 "road: add --speed U (the vehicle's speed, m/s) and --duration T" -- road --class B --psd
expect 2 "tune: which controller (--controller NAME)?" -- tune scenarios/paper_class_a.lua
# one check of a controller's name, wherever one is taken
expect 2 "tune: --controller: unknown controller \"PID\"; did you mean pid?" -- \
    tune scenarios/paper_class_a.lua --controller PID
expect 2 "tune: --reference: unknown controller \"Passive\"; did you mean passive?" -- \
    tune scenarios/paper_class_a.lua --controller pid --reference Passive
expect 2 "run: controllers: unknown controller \"MPC\"; did you mean mpc?" -- \
    run scenarios/paper_class_a.lua --set controllers=passive,MPC
expect 2 "tune: passive has no gains to tune" -- tune scenarios/paper_class_a.lua --controller passive
expect 2 "validate: add --speed KMH" -- validate --measured docs/examples/measured_20kmh.csv --gq 20e-6
expect 2 "validate: add --measured FILE or --measured-rms R" -- validate --speed 20 --gq 20e-6
expect 2 "validate: --measured FILE or --measured-rms R, not both" -- \
    validate --measured docs/examples/measured_20kmh.csv --measured-rms 0.2 --speed 20 --gq 20e-6
expect 2 "fuzzy: --eval: \"hev\" is not an axis (heave, pitch or roll)" -- fuzzy --eval hev 0.1 0

# Every command reads its options through one parser (src/app/cli.c): a
# value option given last, a number out of range or not one, a fraction
# where a whole number goes, an unknown option, a word where none goes, a
# second positional argument.
a=scenarios/paper_class_a.lua
expect 2 "--every needs a value" -- run $a --csv "$tmp/r.csv" --every
expect 2 "--max-cpu: -1 is out of range" -- run $a --max-cpu -1
expect 2 "--rate: \"fast\" is not a number" -- run $a --csv "$tmp/r.csv" --rate fast
expect 2 "one scenario at a time (got \"$a\" and \"x.lua\")" -- run $a x.lua
expect 2 "--plot needs a value" -- merge "$tmp/a.jsonl" --plot
expect 2 "unknown option \"--jsn\"" -- merge "$tmp/a.jsonl" --jsn
expect 2 "--set needs a value" -- modes --set
expect 2 "unexpected argument \"x\"" -- modes x
expect 2 "--speed needs a value" -- road --class B --duration 2 --psd --speed
expect 2 "unknown option \"--clas\"" -- road --clas B --speed 10 --duration 2 --psd
expect 2 "--scenario needs a value" -- bench --scenario
expect 2 "give --trust too if you trust the file" -- bench --scenario scenarios/paper_bump.lua
expect 2 "--evaluations: 1 is out of range" -- tune $a --controller pid --evaluations 1
expect 2 "--controller needs a value" -- tune $a --controller
expect 2 "--eval needs 3 values" -- fuzzy --eval heave 0.1
expect 2 "--eval E: \"x\" is not a number" -- fuzzy --eval heave x 0
expect 2 "--fs: 0 is out of range" -- validate --measured docs/examples/measured_20kmh.csv --speed 20 --gq 20e-6 --fs 0
expect 2 "unexpected argument \"x\"" -- validate x
expect 2 "--evaluations needs a value" -- calibrate --ruler-mm 3 --point 20:0.26 --out "$tmp/c.lua" --evaluations
expect 2 "unknown option \"--poin\"" -- calibrate --ruler-mm 3 --poin 20:0.26
expect 2 "one section at a time (got \"road\" and \"mpc\")" -- fields road mpc
expect 2 "--points: \"many\" is not a number" -- frf --points many
expect 2 "--fmax: 0 is out of range" -- psd $a --fmax 0
expect 2 "N: 9 is out of range" -- lab 9
expect 2 "N: \"1.5\" is not a whole number" -- lab 1.5
expect 2 "at most 64 --set options" -- run $a $(for i in $(seq 65); do printf -- '--set duration=2 '; done)

# JSON stays JSON whatever the name holds: quotes, backslashes, a control byte.
scenario name 'return cablab.scenario { name = "say \"hi\" \\ back\1slash\n", duration = 2, controllers = { "passive" } }'
json_ok() {  # json_ok WHAT: stdout of the last command parses as JSON
    if ! command -v python3 >/dev/null; then echo "skip $1: no python3 to parse JSON"
    elif python3 -m json.tool "$tmp/json" >/dev/null 2>"$tmp/jerr"; then echo "ok  0  $1 parses as JSON"
    else fail "$1 is not JSON: $(cat "$tmp/jerr")"
    fi
}
"$cablab" run "$tmp/name.lua" --json >"$tmp/json" 2>"$tmp/err" || fail "run --json: exit $?: $(cat "$tmp/err")"
json_ok "run --json with quotes, backslashes and a control byte in the name"
"$cablab" tune "$tmp/name.lua" --controller pid --evaluations 3 --json >"$tmp/json" 2>"$tmp/err" ||
    fail "tune --json: exit $?: $(cat "$tmp/err")"
json_ok "tune --json with quotes, backslashes and a control byte in the name"
# a scenario's print goes to stderr when stdout is the document
scenario prints 'print("a line of the scenario")
return cablab.scenario { duration = 2, settle = 0.5, controllers = { "passive", "pid" } }'
for c in "tune $tmp/prints.lua --controller pid --evaluations 2" "psd $tmp/prints.lua"; do
    # shellcheck disable=SC2086 # c is a command line of words
    "$cablab" $c --json >"$tmp/json" 2>"$tmp/err" || fail "${c%% *} --json: exit $?: $(cat "$tmp/err")"
    json_ok "${c%% *} --json of a scenario that prints"
    grep -q "a line of the scenario" "$tmp/err" || fail "${c%% *} --json: the scenario's print is not on stderr"
done
# refused in the search's process, or before it: no document, as without --json
expect 2 "--param pid.kp takes 3 numbers" -- tune $a --controller pid --param pid.kp=6000,1500 --json
expect 2 "tune: passive has no gains to tune" -- tune $a --controller passive --json
expect 2 "--out $a: that is the scenario" -- tune $a --controller pid --out $a --json
"$cablab" validate --measured docs/examples/measured_20kmh.csv --speed 20 --ruler-mm 3 --json >"$tmp/json" 2>"$tmp/err" ||
    fail "validate --json: exit $?: $(cat "$tmp/err")"
json_ok "validate --json"

# A shipped scenario copied elsewhere still finds its gains and plugins,
# run from another directory too.
cp scenarios/paper_class_a.lua "$tmp/mine.lua"
cablab_abs=$(cd "$(dirname "$cablab")" && pwd)/$(basename "$cablab")
if (cd "$tmp" && "$cablab_abs" run mine.lua --set duration=1.5 >"$tmp/out" 2>"$tmp/err"); then
    echo "ok  0  a copied scenario runs from its own directory"
else
    fail "a copied scenario: $(head -c 300 "$tmp/err")"
fi

# Tables and headers say what ran: the overrides, the class a given G_q
# lies in, a faulted lane marked, no "-0%", no best where nothing moves.
"$cablab" run scenarios/fault_nan.lua --set duration=6 --set road.gq_n0=1e-4 >"$tmp/out" 2>/dev/null
grep -q "^overrides: duration=6 road.gq_n0=1e-4" "$tmp/out" || fail "the table header lacks the overrides: $(head -3 "$tmp/out")"
grep -q "class B, G_q(n0) 0.0001 m^3 as given" "$tmp/out" || fail "the header names the wrong class: $(sed -n 2p "$tmp/out")"
grep -q "nan_at_5s !" "$tmp/out" && grep -q "^! the controller faulted" "$tmp/out" || fail "the faulted lane is not marked"
grep -q -- "-0%" "$tmp/out" && fail "a table shows -0%"
"$cablab" run scenarios/paper_bump.lua --set duration=2 >"$tmp/out" 2>/dev/null
grep "^roll  rms" "$tmp/out" | grep -q '\*' && fail "a best is marked on the bump's roll, which does not move"
"$cablab" run scenarios/paper_class_a.lua --set duration=2 --set road.gq_n0=1e-4 --json >"$tmp/json" 2>/dev/null
if command -v python3 >/dev/null; then
    python3 -c 'import json,sys; s=json.load(open(sys.argv[1]))["scenario"]; assert s["road"]["class"]=="B" and s["overrides"]==["duration=2","road.gq_n0=1e-4"] and s["settings"]["mpc"]["horizon"]==30 and s["settings"]["mpc"]["moves"]==12' "$tmp/json" ||
        fail "run --json does not record the class, the overrides and the settings"
fi
echo "ok  0  headers and tables say what ran"

# A result that cannot be written is a failure, named on stderr.
if [ -w /dev/full ]; then
    "$cablab" run scenarios/paper_class_a.lua --set duration=2 --json >/dev/full 2>"$tmp/err"
    rc=$?
    if [ "$rc" -ne 2 ]; then fail "run --json > /dev/full: exit $rc, want 2"
    elif ! grep -q "writing the output failed" "$tmp/err"; then fail "run --json > /dev/full: $(cat "$tmp/err")"
    else echo "ok  2  $(cat "$tmp/err")"
    fi
    "$cablab" tune scenarios/paper_class_a.lua --controller pid --set duration=2 --evaluations 2 --json \
        >/dev/full 2>"$tmp/err"
    rc=$?
    if [ "$rc" -ne 2 ] || ! grep -q "writing the output failed" "$tmp/err"; then
        fail "tune --json > /dev/full: exit $rc, want 2: $(cat "$tmp/err")"
    else echo "ok  2  tune --json: $(tail -1 "$tmp/err")"
    fi
fi

# --help for the program and every command it lists.
commands=$("$cablab" --help | awk '/^commands:/ { on = 1; next } on && /^  [a-z]/ { print $1 } on && /^$/ { exit }')
[ -n "$commands" ] || fail "cablab --help lists no commands"
for c in $commands; do
    if "$cablab" "$c" --help >"$tmp/out" 2>"$tmp/err" && grep -q "usage: cablab $c" "$tmp/out" && [ ! -s "$tmp/err" ]; then
        echo "ok  0  cablab $c --help"
    else
        fail "cablab $c --help: $(head -c 200 "$tmp/err")"
    fi
done

# JSON stays valid UTF-8 whatever bytes a script puts in the scenario's
# name, its file name or a fault message: each invalid sequence becomes
# U+FFFD (json.tool reads the document as strict UTF-8).
printf '%s\n' 'return cablab.controller { name = "hostile", step = function() error("bad \xff\xc0\xaf \xed\xa0\x80 \xf4\x90\x80\x80 \x1b[31m", 0) end }' >"$tmp/hostile.lua"
printf '%s\n' 'return cablab.scenario { name = "n\xfe\xe2\x82", duration = 2, controllers = { "passive", "hostile.lua" } }' >"$tmp/bytes$(printf '\xff').lua"
"$cablab" run "$tmp/bytes$(printf '\xff').lua" --json >"$tmp/json" 2>"$tmp/err"
[ $? -eq 3 ] || fail "run --json with a failing plugin: want exit 3: $(cat "$tmp/err")"
json_ok "run --json with invalid UTF-8 in the name, the file name and a fault message"

# In-range weights whose Riccati equation breaks down, or whose QP is not
# strictly convex: an input error naming them, not GSL's abort (exit 134).
expect 2 "(mpc.q_acc, mpc.q_vel, mpc.q_iso, mpc.q_travel, mpc.r)" -- \
    run scenarios/paper_class_a.lua --set mpc.q_acc=1e9,1,1 --set mpc.r=1e-9 --set mpc.q_iso=0,0,0
expect 2 "not strictly convex (raise mpc.r)" -- \
    run scenarios/paper_class_a.lua --set mpc.q_acc=1e9,1,1 --set mpc.r=1e-9 --set mpc.q_vel=0,0,0 \
    --set mpc.q_iso=0,0,0 --set mpc.terminal=false
scenario lqr 'return cablab.lqr(nil, { q_acc = { 1e9, 1, 1 }, r = 1e-9 })'
expect 2 "lqr.lua:1: lqr: the Riccati equation has no stabilising solution" -- run "$tmp/lqr.lua"

# Numbers that overflow to infinity are refused as not finite, by name.
expect 2 "road.speed: must be a finite number" -- run scenarios/paper_class_a.lua --set road.speed=1e999
expect 2 "mpc.q_acc: must be a finite number" -- run scenarios/paper_class_a.lua --set mpc.q_acc=1,inf,1
expect 2 "skyhook.c_sky: must be a finite number" -- run scenarios/paper_class_a.lua --set skyhook.c_sky=1e999

# The time column is not a measurement to validate against.
expect 2 "column \"t\" is the time column" -- \
    validate --measured docs/examples/measured_20kmh.csv --speed 20 --ruler-mm 3 --column t

# A road record too big to be meant: refused before anything is written.
expect 2 "about 631 GB of CSV, more than the 2 GB limit: shorten --duration" -- \
    road --duration 86400 --dt 1e-5 --speed 10 --csv "$tmp/huge.csv"
[ -e "$tmp/huge.csv" ] && fail "cablab road with a huge record left a file behind"

# An unknown terminal is bad input (2), not a diverged simulation (1).
TERM=cablab-no-such-terminal expect 2 "TERM=cablab-no-such-terminal: not a terminal type" -- tui

finish
