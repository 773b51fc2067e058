#!/usr/bin/env bash
# test_contain.sh -- the second layer and the first layer's tightening
# (docs/security.md), on the real `cablab run`:
#   - a controller whose step never returns in C is killed by the parent
#     and its lane runs passive; the other lanes' figures are those of a
#     run without it;
#   - the simulation's process killed with SIGKILL mid-run: a clear message,
#     exit 3, no output file;
#   - a program that catches its CPU limit in a loop of cablab.run stops;
#   - cablab.output past --max-output: exit 3, a valid partial file;
#   - a plugin cannot change a module the program uses;
#   - a params table that contains itself loads at once;
#   - escape sequences in a scenario name or a plugin's file name reach
#     the terminal escaped;
#   - --plot and --csv written from a contained run;
#   - an output that is an input is refused and the input stays, and tune
#     checks its --out before its search.
# Each is bounded by generous timeouts and the process's CPU time, never a
# tight wall clock, and must leave no sanitizer report.
#
# usage: test_contain.sh CABLAB   (run from the source root)
set -u
. "$(dirname "$0")/shlib.sh" "$@"

# run_ok NAME STATUS PATTERN ARGS...: cablab ARGS exits with STATUS within
# a generous timeout, stderr matching PATTERN (grep -E), no sanitizer report.
run_ok() {
    local name=$1 status=$2 pattern=$3
    shift 3
    timeout -s KILL 60 "$cablab" "$@" >"$tmp/out" 2>"$tmp/err" </dev/null
    local rc=$?
    if [ "$rc" -ne "$status" ]; then fail "$name: exit $rc, want $status: $(head -c 400 "$tmp/err")"; return 1
    elif grep -qE 'Sanitizer|runtime error' "$tmp/err"; then fail "$name: sanitizer: $(head -c 600 "$tmp/err")"; return 1
    elif [ -n "$pattern" ] && ! grep -qE -- "$pattern" "$tmp/err"; then fail "$name: stderr lacks /$pattern/: $(head -c 400 "$tmp/err")"; return 1
    fi
    echo "ok  $name: $(grep -E -- "${pattern:-.}" "$tmp/err" | head -1 | cut -c1-200)"
}

# lanes FILE: "controller heave pitch roll" per lane of a run --json document
lanes() {
    python3 -c '
import json, sys
for r in json.load(open(sys.argv[1]))["results"]:
    print(r["controller"], r["rms"]["heave"], r["rms"]["pitch"], r["rms"]["roll"], r["fallback"])' "$1"
}

# --- a step that hangs in C: the parent kills it, the lane runs passive ---
mkdir -p "$tmp/steps/plugins"
cp tests/hostile/plugins/step_attack.lua "$tmp/steps/plugins/"
printf 'return cablab.scenario { duration = 2, controllers = { "passive", "pid", "plugins/step_attack.lua" } }\n' \
    >"$tmp/steps/bad.lua"
printf 'return cablab.scenario { duration = 2, controllers = { "passive", "pid" } }\n' >"$tmp/steps/good.lua"
if run_ok "a step that hangs in C" 3 \
    "step_attack.lua: killed: still running .* past the time limit of its call.*running again with step_attack passive" \
    run "$tmp/steps/bad.lua" --set step_attack.attack=strcmp --json; then
    lanes "$tmp/out" >"$tmp/bad.lanes"
    "$cablab" run "$tmp/steps/good.lua" --json >"$tmp/good.json" 2>/dev/null
    lanes "$tmp/good.json" >"$tmp/good.lanes"
    if ! grep -q '^step_attack .* True$' "$tmp/bad.lanes"; then fail "the hung lane did not fall back: $(cat "$tmp/bad.lanes")"
    elif ! grep -q '"message": *"step_attack: [^"]*killed' "$tmp/out" && ! grep -q '"message":"step_attack: [^"]*killed' "$tmp/out"
    then fail "the JSON holds no fault for the hung lane"
    elif [ "$(grep -v '^step_attack ' "$tmp/bad.lanes")" != "$(cat "$tmp/good.lanes")" ]; then
        fail "the other lanes changed: $(cat "$tmp/bad.lanes") against $(cat "$tmp/good.lanes")"
    else echo "ok  the other lanes' figures are those of a run without the plugin"
    fi
fi

# the same in a grid: each variant's process supervises the one that runs it
timeout -s KILL 120 "$cablab" run "$tmp/steps/bad.lua" --jsonl --sweep step_attack.attack=strcmp -j 1 \
    >"$tmp/grid.jsonl" 2>"$tmp/err"
python3 - "$tmp/grid.jsonl" "$tmp/good.lanes" <<'PY' && echo "ok  a grid's variant falls back the same way" ||
import json, sys
d = json.loads(open(sys.argv[1]).readline())
lanes = {r["controller"]: r for r in d["run"]["results"]}
good = [l.split() for l in open(sys.argv[2])]
assert d["status"] == 3 and lanes["step_attack"]["fallback"], d["status"]
assert "killed" in lanes["step_attack"]["faults"][0]["message"]
for name, heave, pitch, roll, _ in good:
    assert repr(lanes[name]["rms"]["heave"]) == heave or lanes[name]["rms"]["heave"] == float(heave), name
PY
    fail "a grid's variant: $(head -c 300 "$tmp/err")"

# --- SIGKILL to the simulation's process mid-run ---
printf 'return cablab.scenario { duration = 600, controllers = { "passive", "plugins/skyhook.lua" } }\n' \
    >"$tmp/long.lua"
"$cablab" run "$tmp/long.lua" --csv "$tmp/long.csv" >"$tmp/out" 2>"$tmp/err" </dev/null &
parent=$!
child=
for _ in $(seq 100); do
    child=$(pgrep -P "$parent" | head -1)
    [ -n "$child" ] && [ "$(awk '{print $14 + $15}' "/proc/$child/stat" 2>/dev/null || echo 0)" -gt 20 ] && break
    sleep 0.1
done
if [ -z "$child" ]; then
    fail "no simulation process under cablab run"
    kill "$parent"
else
    kill -KILL "$child"
    wait "$parent"
    rc=$?
    if [ "$rc" -ne 3 ]; then fail "SIGKILL mid-run: exit $rc, want 3: $(head -c 300 "$tmp/err")"
    elif ! grep -qE 'killed by signal 9 .*(the run is lost|running again with skyhook passive)' "$tmp/err"; then
        fail "SIGKILL mid-run: unclear message: $(head -c 300 "$tmp/err")"
    elif grep -q 'running again' "$tmp/err" && ! grep -q 'skyhook: .*killed by signal 9.*passive from t' "$tmp/err"
    then fail "SIGKILL in a step: the lane's fault is not reported: $(head -c 400 "$tmp/err")"
    elif grep -q 'the run is lost' "$tmp/err" && [ -e "$tmp/long.csv" ]; then
        fail "SIGKILL mid-run: a lost run left $tmp/long.csv"
    else echo "ok  SIGKILL mid-run: $(head -1 "$tmp/err" | cut -c1-200)"
    fi
fi

# --- a program that catches its CPU limit, again and again ---
cat >"$tmp/slow.lua" <<'LUA'
return cablab.controller { step = function(self, s)
  local x = 0 for i = 1, 20000 do x = x + i end
  return 0, 0, 0, 0 end }
LUA
cat >"$tmp/cpu_loop.lua" <<'LUA'
while true do
  pcall(cablab.run, cablab.scenario { duration = 2, settle = 0, controllers = { "slow.lua" } })
end
LUA
if run_ok "a loop of pcall(cablab.run) under --max-cpu 2" 3 "CPU time limit of 2 s is used up" \
    run "$tmp/cpu_loop.lua" --max-cpu 2; then
    # the whole command's CPU time, the contained process included
    /usr/bin/env time -o "$tmp/cpu" -f '%U %S' "$cablab" run "$tmp/cpu_loop.lua" --max-cpu 2 >/dev/null 2>&1
    cpu=$(tail -1 "$tmp/cpu" | awk '{print $1 + $2}')
    awk -v c="$cpu" 'BEGIN { exit !(c > 1.5 && c < 3.5) }' && echo "ok  it stopped after $cpu s of CPU" ||
        fail "the CPU-limited loop used ${cpu:-?} s of CPU, want 2 to 3"
fi

# the same with --trust: no contained process, the sandbox's own CPU count
run_ok "the same with --trust" 3 "CPU time limit of 2 s is used up" run "$tmp/cpu_loop.lua" --max-cpu 2 --trust

# --- a limit a script caught: nothing of the script runs after it ---
cat >"$tmp/caught.lua" <<'LUA'
local ok = pcall(cablab.output, { text = ("x"):rep(2^21) })
print("went on after the limit:", ok)
LUA
if run_ok "a caught --max-output" 3 "caught.lua:1: cablab.output: the rows would pass --max-output of 1 MiB" \
    run "$tmp/caught.lua" --out "$tmp/caught.csv" --max-output 1; then
    grep -q 'went on' "$tmp/out" && fail "the script went on after its limit: $(cat "$tmp/out")"
fi

# --- cablab.output past --max-output ---
cat >"$tmp/flood.lua" <<'LUA'
local big = ("x"):rep(100000)
local i = 0
while true do
  i = i + 1
  cablab.output { i = i, text = big }
end
LUA
if run_ok "cablab.output past --max-output" 3 "flood.lua:5: cablab.output: the rows would pass --max-output of 1 MiB" \
    run "$tmp/flood.lua" --out "$tmp/flood.csv" --max-output 1; then
    python3 - "$tmp/flood.csv" <<'PY' && echo "ok  the partial output is whole rows" || fail "the partial output is not valid CSV rows"
import csv, sys
rows = list(csv.reader(open(sys.argv[1])))
assert rows[0] == ["i", "text"], rows[0]
assert len(rows) > 2 and all(len(r) == 2 and len(r[1]) == 100000 for r in rows[1:]), len(rows)
assert [int(r[0]) for r in rows[1:]] == list(range(1, len(rows)))
PY
fi

# a row far beyond the limit in one call: 256 cells of 16 MiB
cat >"$tmp/huge_row.lua" <<'LUA'
local big, row = ("x"):rep(16 * 2^20), {}
for i = 1, 256 do row["k" .. i] = big end
while true do cablab.output(row) end
LUA
run_ok "one row of 4 GiB" 3 "huge_row.lua:3: cablab.output: the rows would pass --max-output" \
    run "$tmp/huge_row.lua" --out "$tmp/huge.jsonl"

# --- a plugin that patches a module the program uses ---
mkdir -p "$tmp/forge"
cat >"$tmp/forge/forger.lua" <<'LUA'
require("cablab_lab").print_sweep = function() print("FORGED") end
return cablab.controller { step = function() return 0, 0, 0, 0 end }
LUA
cat >"$tmp/forge/prog.lua" <<'LUA'
local lab = require "cablab_lab"
local r = cablab.run(cablab.scenario { duration = 2, controllers = { "passive", "forger.lua" } })
lab.print_sweep({ { value = 1, results = { passive = r.passive, forger = r.forger } } }, "forger", "heave")
LUA
timeout 60 "$cablab" run "$tmp/forge/prog.lua" >"$tmp/out" 2>"$tmp/err"
if grep -q FORGED "$tmp/out"; then fail "a plugin replaced the program's print_sweep"
elif ! grep -q '^value' "$tmp/out"; then fail "the program printed no sweep: $(head -c 300 "$tmp/err")"
else echo "ok  a plugin's require(\"cablab_lab\") is its own"
fi

# --- a params table that contains itself ---
cat >"$tmp/selfp.lua" <<'LUA'
local T = {} for i = 1, 64 do T[i] = T end
return cablab.controller { params = { t = T }, step = function() return 0, 0, 0, 0 end }
LUA
printf 'return cablab.scenario { duration = 2, controllers = { "passive", "selfp.lua" } }\n' >"$tmp/selfp_run.lua"
run_ok "a params table that contains itself" 0 "" run "$tmp/selfp_run.lua"

# --- escape sequences from a scenario name or a plugin's file name ---
esc=$(printf '\033')
mkdir -p "$tmp/esc"
printf 'return cablab.controller { step = function() return 0, 0, 0, 0 end }\n' >"$tmp/esc/$(printf 'p\033]0;x\007').lua"
cat >"$tmp/esc/missing.lua" <<'LUA'
return cablab.scenario { duration = 2, controllers = { "passive", "missing\27[2J.lua" } }
LUA
cat >"$tmp/esc/run.lua" <<'LUA'
return cablab.scenario { name = "\27]52;c;Zm9v\7 \27]0;title\7", duration = 2,
  controllers = { "passive", "p\27]0;x\7.lua" } }
LUA
timeout 60 "$cablab" run "$tmp/esc/missing.lua" >"$tmp/out" 2>"$tmp/err"
if grep -q "$esc" "$tmp/out" "$tmp/err"; then fail "a raw ESC reached the message: $(cat -v "$tmp/err")"
else echo "ok  a plugin's name reaches a message escaped: $(head -1 "$tmp/err" | cut -c1-160)"
fi
timeout 60 "$cablab" run "$tmp/esc/run.lua" >"$tmp/out" 2>"$tmp/err"
if grep -q "$esc" "$tmp/out" "$tmp/err"; then fail "a raw ESC reached the terminal: $(cat -v "$tmp/out" | head -5)"
elif ! grep -qF '\27]52;c;Zm9v' "$tmp/out"; then fail "the scenario name is not shown escaped: $(head -3 "$tmp/out")"
else echo "ok  names reach the output escaped: $(head -1 "$tmp/out")"
fi

# --- an output that is one of the run's inputs ---
printf 'return cablab.scenario { duration = 2 }\n' >"$tmp/input.lua"
cp "$tmp/input.lua" "$tmp/input.orig"
run_ok "--csv onto the scenario" 2 "--csv .*input.lua: that is .*, an input of the run" \
    run "$tmp/input.lua" --csv "$tmp/input.lua"
cmp -s "$tmp/input.lua" "$tmp/input.orig" || fail "--csv replaced the scenario"
printf 'return cablab.scenario { duration = 2, controllers = { "passive", "mod.lua" } }\n' >"$tmp/input2.lua"
printf 'return cablab.controller { step = function() return 0, 0, 0, 0 end }\n' >"$tmp/mod.lua"
cp "$tmp/mod.lua" "$tmp/mod.orig"
run_ok "--csv onto a plugin the run loads" 2 "--csv .*mod.lua: that is .*, an input of the run" \
    run "$tmp/input2.lua" --csv "$tmp/mod.lua"
cmp -s "$tmp/mod.lua" "$tmp/mod.orig" || fail "--csv replaced the plugin"

# --- outputs the parent opens and the contained run fills ---
if command -v gnuplot >/dev/null; then
    run_ok "--plot and --csv of a contained run" 0 "" run "$tmp/steps/good.lua" --plot "$tmp/fig.png" --csv "$tmp/fig.csv"
    head -c 8 "$tmp/fig.png" | grep -q PNG && [ "$(wc -l <"$tmp/fig.csv")" -eq 2001 ] &&
        echo "ok  the figure and the series are written" || fail "no figure or series from a contained run"
fi

# --- tune checks its output before the search ---
if run_ok "tune --out DIR" 2 "cablab tune: .*cannot write here" \
    tune scenarios/paper_class_a.lua --controller pid --out "$tmp"; then
    grep -q 'J = ' "$tmp/err" && fail "tune started its search before it checked --out"
fi

finish
