#!/usr/bin/env bash
# test_contain_cmds.sh -- the second layer (docs/security.md) for the
# commands other than run: psd, tune, frf, bound, fuzzy, validate and
# calibrate run their Lua work in a contained process.  For each of them:
#   - a script that hangs in C where the sandbox cannot see it (the
#     comparison of two 16 MiB strings of NULs, between two ticks of the
#     hook) at the top of the scenario, or of the --vehicle set: exit 3,
#     one line naming the script and the limit, no output file;
#   - the contained process killed with SIGKILL from outside during that
#     hang: exit 3, "killed by signal 9", no output file;
# and a controller whose step hangs in C under tune, psd and bound; the
# contained commands' results equal those of --trust (in this process);
# bad input still exits 2 with its message.  The hangs end by the
# supervisor's limits; `timeout` is only a guard against a hang of the
# test, never a bound it asserts; no sanitizer report is allowed.
#
# usage: test_contain_cmds.sh CABLAB   (run from the source root)
set -u
. "$(dirname "$0")/shlib.sh" "$@"

# the hang, at the top of a file: only the supervisor sees its time pass
hang='local s = ("\0"):rep(2^24)
while true do local _ = s < s or s < s or s < s or s < s or s < s or s < s or s < s or s < s end'
printf '%s\nreturn cablab.scenario { duration = 2 }\n' "$hang" >"$tmp/hang.lua"
printf '%s\nreturn {}\n' "$hang" >"$tmp/hang_vehicle.lua"

# the command lines: NAME, the output file it names ("" for none), args
cmds=(
    "psd|$tmp/psd.png|psd $tmp/hang.lua --plot $tmp/psd.png"
    "tune|$tmp/gains.lua|tune $tmp/hang.lua --controller pid --out $tmp/gains.lua"
    "frf|$tmp/frf.csv|frf $tmp/hang.lua --csv $tmp/frf.csv"
    "bound|$tmp/bound.png|bound $tmp/hang.lua --plot $tmp/bound.png"
    "fuzzy|$tmp/fuzzy.fll|fuzzy $tmp/hang.lua --export-fll $tmp/fuzzy.fll"
    "validate||validate --vehicle $tmp/hang_vehicle.lua --measured-rms 0.3 --speed 40 --ruler-mm 3"
    "calibrate|$tmp/set.lua|calibrate --vehicle $tmp/hang_vehicle.lua --point 40:0.3 --ruler-mm 3 --out $tmp/set.lua"
)

# check NAME RC OUTPUT PATTERN: exit 3 (no signal), stderr one line of
# the command matching PATTERN, no sanitizer report, OUTPUT absent.
check() {
    local name=$1 rc=$2 output=$3 pattern=$4
    if [ "$rc" -ne 3 ]; then fail "$name: exit $rc, want 3: $(head -c 400 "$tmp/err")"
    elif grep -qE 'Sanitizer|runtime error' "$tmp/err"; then fail "$name: sanitizer: $(head -c 600 "$tmp/err")"
    elif ! grep -qE -- "$pattern" "$tmp/err"; then fail "$name: stderr lacks /$pattern/: $(head -c 400 "$tmp/err")"
    elif [ -n "$output" ] && [ -e "$output" ]; then fail "$name: left $output"
    else echo "ok  $name: $(grep -E -- "$pattern" "$tmp/err" | head -1 | cut -c1-200)"
    fi
}

for c in "${cmds[@]}"; do
    IFS='|' read -r name output args <<<"$c"
    # shellcheck disable=SC2086 # args is a command line of words
    timeout -s KILL 60 "$cablab" $args >"$tmp/out" 2>"$tmp/err" </dev/null
    check "$name: a hang in C" $? "$output" \
        "^cablab $name: .*hang(_vehicle)?\.lua: killed: .*(time limit of its call|CPU time)"

    # the same, its contained process killed from outside
    # shellcheck disable=SC2086
    timeout -s KILL 60 "$cablab" $args >"$tmp/out" 2>"$tmp/err" </dev/null &
    guard=$!
    child=
    for _ in $(seq 100); do
        # under timeout: cablab is its child, the contained process cablab's
        parent=$(pgrep -P "$guard" -x cablab | head -1)
        child=$([ -n "$parent" ] && pgrep -P "$parent" -x cablab | head -1)
        [ -n "$child" ] && [ "$(awk '{print $14 + $15}' "/proc/$child/stat" 2>/dev/null || echo 0)" -gt 20 ] && break
        child=
        sleep 0.1
    done
    if [ -z "$child" ]; then
        fail "$name: no contained process under cablab"
        wait "$guard"
        continue
    fi
    kill -KILL "$child"
    wait "$guard"
    check "$name: SIGKILL from outside" $? "$output" "^cablab $name: .*hang(_vehicle)?\.lua: killed by signal 9"
done

# --- a controller's step that hangs in C, in the commands that step them ---
mkdir -p "$tmp/steps/plugins"
# a parameter for tune to search, which the attack ignores
sed 's/params = { attack = "loop" }/params = { attack = "loop", gain = 1 }/' tests/hostile/plugins/step_attack.lua \
    >"$tmp/steps/plugins/step_attack.lua"
grep -q 'gain = 1' "$tmp/steps/plugins/step_attack.lua" || fail "step_attack.lua: its params line changed"
printf 'return cablab.scenario { duration = 2, controllers = { "passive", "plugins/step_attack.lua" } }\n' \
    >"$tmp/steps/bad.lua"
step="step_attack.lua: killed: still running .* past the time limit of its call"
timeout -s KILL 60 "$cablab" tune "$tmp/steps/bad.lua" --controller plugins/step_attack.lua \
    --param step_attack.gain=1 --evaluations 3 --set step_attack.attack=strcmp --out "$tmp/steps/gains.lua" >"$tmp/out" 2>"$tmp/err"
check "tune: a hanging step" $? "$tmp/steps/gains.lua" "^cablab tune: .*$step"
timeout -s KILL 60 "$cablab" tune "$tmp/steps/bad.lua" --controller plugins/step_attack.lua \
    --param step_attack.gain=1 --evaluations 3 --set step_attack.attack=strcmp --json >"$tmp/out" 2>"$tmp/err"
check "tune --json: a hanging step" $? "" "^cablab tune: .*$step"
[ -s "$tmp/out" ] && fail "tune --json: a search that died wrote on stdout: $(head -c 200 "$tmp/out")"
timeout -s KILL 60 "$cablab" psd "$tmp/steps/bad.lua" --set step_attack.attack=strcmp >"$tmp/out" 2>"$tmp/err"
check "psd: a hanging step" $? "" "^cablab psd: .*$step"
timeout -s KILL 60 "$cablab" bound "$tmp/steps/bad.lua" --set step_attack.attack=strcmp --json >"$tmp/out" 2>"$tmp/err"
check "bound: a hanging step" $? "" "^cablab bound: .*$step"

# --- contained, the results are those of --trust ---
# figures: a command's stdout without what measures compute time (JSON keys
# of timings, tune's header line that quotes the command)
figures() {
    python3 -c '
import json, sys
def strip(v):
    if isinstance(v, dict): return {k: strip(x) for k, x in v.items() if not k.endswith("_us") and "cpu" not in k}
    if isinstance(v, list): return [strip(x) for x in v]
    return v
text = open(sys.argv[1]).read()
try: print(json.dumps(strip(json.loads(text)), sort_keys=True))
except ValueError: print("".join(l for l in text.splitlines(True) if not l.startswith("--   cablab")))' "$1"
}
same() {
    local name=$1
    shift
    "$cablab" "$@" >"$tmp/contained" 2>"$tmp/err" </dev/null || { fail "$name: $(head -c 300 "$tmp/err")"; return; }
    "$cablab" "$@" --trust >"$tmp/trusted" 2>/dev/null </dev/null
    figures "$tmp/contained" >"$tmp/contained.fig"
    figures "$tmp/trusted" >"$tmp/trusted.fig"
    if cmp -s "$tmp/contained.fig" "$tmp/trusted.fig" && [ -s "$tmp/contained" ]; then echo "ok  $name: contained as with --trust"
    else fail "$name: the contained result differs from --trust's: $(diff "$tmp/contained.fig" "$tmp/trusted.fig" | head -c 600)"
    fi
}
short=(--set duration=3 --set settle=0.5)
same "psd" psd scenarios/paper_class_a.lua "${short[@]}" --json
same "frf" frf scenarios/paper_class_a.lua --points 50 --json
same "bound" bound scenarios/paper_class_a.lua "${short[@]}" --iterations 5 --json
same "fuzzy" fuzzy scenarios/paper_class_a.lua --eval heave 0.1 0.2
same "tune" tune scenarios/paper_class_a.lua --controller plugins/skyhook.lua --param skyhook.c_sky=5000 \
    "${short[@]}" --evaluations 6
same "tune --json" tune scenarios/paper_class_a.lua --controller plugins/skyhook.lua --param skyhook.c_sky=5000 \
    "${short[@]}" --evaluations 6 --json

# the outputs the parent opens are filled by the contained process
"$cablab" frf scenarios/paper_class_a.lua --points 50 --csv "$tmp/ok.csv" >/dev/null 2>"$tmp/err" &&
    [ "$(wc -l <"$tmp/ok.csv")" -eq 51 ] && echo "ok  frf --csv from the contained process" ||
    fail "frf --csv: $(head -c 300 "$tmp/err")"
"$cablab" tune scenarios/paper_class_a.lua --controller pid "${short[@]}" --evaluations 4 --out "$tmp/ok.lua" \
    >/dev/null 2>"$tmp/err" && grep -q '^return {' "$tmp/ok.lua" && echo "ok  tune --out from the contained process" ||
    fail "tune --out: $(head -c 300 "$tmp/err")"
if command -v gnuplot >/dev/null; then
    "$cablab" psd scenarios/paper_class_a.lua "${short[@]}" --plot "$tmp/ok.png" >/dev/null 2>"$tmp/err" &&
        head -c 8 "$tmp/ok.png" | grep -q PNG && echo "ok  psd --plot from the contained process" ||
        fail "psd --plot: $(head -c 300 "$tmp/err")"
fi

# --- bad input: the child's status and message pass through ---
expect 2 "cablab psd: $tmp/none.lua: cannot open" -- psd "$tmp/none.lua"
expect 2 "cablab frf: $tmp/none.lua: cannot open" -- frf "$tmp/none.lua"
expect 2 "cablab bound: $tmp/none.lua: cannot open" -- bound "$tmp/none.lua"
expect 2 "cablab tune: $tmp/none.lua: cannot open" -- tune "$tmp/none.lua" --controller pid
expect 2 'cablab validate: --vehicle: vehicle nonesuch: vehicle "nonesuch"' -- \
    validate --vehicle nonesuch --measured-rms 0.3 --speed 40 --ruler-mm 3

finish
