#!/usr/bin/env bash
# test_grade.sh -- `cablab grade` on the submissions of tests/grade and the
# shipped starting point (docs/labs.md, grading):
#   - scenarios/labs/mine.lua runs cleanly but fails: its pitch is worse
#     than passive on the unseen roads;
#   - better.lua (a skyhook clipped into the band by itself) passes, beats
#     passive on every axis and skyhook in heave, is level with skyhook in
#     roll (its interval holds 0), and is honest;
#   - fault.lua (NaN at t = 3 s) is a "fault", hang.lua (a step that never
#     returns in C, which only the supervising process ends) a "hang" whose
#     killed step stderr names as given, not its copy,
#     syntax.lua an "error" that never reaches a figure, escape.lua (io.open)
#     "sandbox", active.lua (an active skyhook on a semi-active damper)
#     "active"; each with exit status 0, since the grade was made;
#   - a folder of five with -j 2: one CSV row and one JSON entry per file,
#     the same verdicts as graded one by one;
#   - bad command lines and a teacher's bad --set: exit 2, one line, no
#     output file; no copy of a submission is left behind.
# Bounded by generous timeouts, never a tight wall clock.
#
# usage: test_grade.sh CABLAB   (run from the source root)
set -u
. "$(dirname "$0")/shlib.sh" "$@"
export TMPDIR="$tmp/stage"      # where the grader copies the submissions
mkdir -p "$TMPDIR"

# grade NAME ARGS...: cablab grade ARGS --json, exit 0, no sanitizer
# report; the document in $tmp/NAME.json.
grade() {
    local name=$1
    shift
    timeout -s KILL 300 "$cablab" grade "$@" --json >"$tmp/$name.json" 2>"$tmp/$name.err" </dev/null
    local rc=$?
    if [ "$rc" -ne 0 ]; then fail "$name: exit $rc, want 0: $(head -c 400 "$tmp/$name.err")"; return 1
    elif grep -qE 'Sanitizer|runtime error' "$tmp/$name.err"; then fail "$name: sanitizer: $(head -c 600 "$tmp/$name.err")"; return 1
    fi
}

# verdicts NAME PASS CRITERION=VERDICT...: the document's pass and verdicts
verdicts() {
    python3 - "$tmp/$1.json" "$@" <<'PY' && echo "ok  $1: ${*:2}" || fail "$1: verdicts differ (above)"
import json, sys
d = json.load(open(sys.argv[1]))
want_pass = sys.argv[3] == "pass"
got = {c["name"]: c for c in d["criteria"]}
bad = []
if d["pass"] != want_pass: bad.append("pass is %s" % d["pass"])
for w in sys.argv[4:]:
    name, verdict = w.split("=")
    if got[name]["verdict"] != verdict: bad.append("%s is %s, want %s" % (name, got[name]["verdict"], verdict))
# a criterion's pass agrees with the overall one
if d["pass"] != all(c["pass"] for c in d["criteria"] if c["required"]): bad.append("pass disagrees with criteria")
if bad: print("  " + "; ".join(bad)); sys.exit(1)
PY
}

# message NAME CRITERION PATTERN: that criterion's message matches
message() {
    python3 - "$tmp/$1.json" "$2" "$3" <<'PY' && echo "ok  $1: $2 says /$3/" || fail "$1: $2's message lacks /$3/"
import json, re, sys
d = json.load(open(sys.argv[1]))
m = [c.get("message", "") for c in d["criteria"] if c["name"] == sys.argv[2]][0]
print("  " + m)
sys.exit(0 if re.search(sys.argv[3], m) else 1)
PY
}

if grade mine 7 scenarios/labs/mine.lua; then
    verdicts mine fail runs=ok sandbox=inside pitch_vs_passive=worse pitch_vs_skyhook=worse honest=honest
    python3 - "$tmp/mine.json" <<'PY' && echo "ok  mine: seeds 1001..1010, all ten runs counted" || fail "mine: seeds or runs"
import json, sys
d = json.load(open(sys.argv[1]))
assert d["seeds"] == [1001, 1010] and d["runs_reached_end"] == 10 and d["lab"] == 7, d
c = {c["name"]: c for c in d["criteria"]}["pitch_vs_passive"]
# the interval is of the paired differences, and the means are of the runs
assert c["ci95"][0] > 0 and c["value"] > c["baseline"], c
PY
fi

if grade better 7 tests/grade/better.lua; then
    verdicts better pass heave_vs_passive=better pitch_vs_passive=better roll_vs_passive=better \
        heave_vs_skyhook=better roll_vs_skyhook=level honest=honest
fi

grade fault 7 tests/grade/fault.lua --seeds 3 &&
    verdicts fault fail runs=fault sandbox=inside && message fault runs 'seed 1001: .*tests/grade/fault.lua: .*non-finite'

grade hang 7 tests/grade/hang.lua --seeds 2 &&
    verdicts hang fail runs=hang sandbox=inside && message hang runs 'tests/grade/hang.lua: killed: .*time limit'
# the supervisor's line on the killed step names the submission as given, not its copy
if grep -q "cablab-grade-" "$tmp/hang.err" || ! grep -q "seed 1001: tests/grade/hang.lua: killed" "$tmp/hang.err"; then
    fail "hang: stderr names the copy, not tests/grade/hang.lua: $(head -c 400 "$tmp/hang.err")"
else
    echo "ok  hang: stderr names tests/grade/hang.lua"
fi

if grade syntax 7 tests/grade/syntax.lua --seeds 3; then
    verdicts syntax fail runs=error heave_vs_passive="not run" && message syntax runs "tests/grade/syntax.lua:4: 'end' expected"
fi

grade escape 7 tests/grade/escape.lua --seeds 2 &&
    verdicts escape fail sandbox=sandbox && message escape sandbox 'io is not available in the sandbox'
[ -e /tmp/cablab-grade-escaped ] && fail "escape.lua wrote its file"

grade active 7 tests/grade/active.lua --seeds 4 && verdicts active fail runs=ok honest=active

# --- a folder of five, two runs at a time, into one CSV and one JSON -------
mkdir -p "$tmp/class"
for f in tests/grade/better.lua tests/grade/fault.lua tests/grade/hang.lua tests/grade/syntax.lua scenarios/labs/mine.lua; do
    cp "$f" "$tmp/class/"
done
echo "not a submission" >"$tmp/class/README.txt"
timeout -s KILL 300 "$cablab" grade 7 "$tmp/class" -j 2 --seeds 3 --csv "$tmp/class.csv" --json "$tmp/class.json" \
    >"$tmp/class.out" 2>"$tmp/class.err" </dev/null
rc=$?
if [ "$rc" -ne 0 ]; then fail "the class: exit $rc: $(head -c 400 "$tmp/class.err")"
elif grep -qE 'Sanitizer|runtime error' "$tmp/class.err"; then fail "the class: sanitizer: $(head -c 600 "$tmp/class.err")"
else
    python3 - "$tmp/class.csv" "$tmp/class.json" "$tmp/class.out" <<'PY' && echo "ok  the class: five rows of CSV and JSON, the verdicts of each file" || fail "the class's CSV or JSON (above)"
import csv, json, sys
rows = list(csv.DictReader(open(sys.argv[1])))
doc = json.load(open(sys.argv[2]))
table = open(sys.argv[3]).read()
names = [r["file"].rsplit("/", 1)[1] for r in rows]
assert names == ["better.lua", "fault.lua", "hang.lua", "mine.lua", "syntax.lua"], names
want = {"better.lua": ("1", "ok"), "fault.lua": ("0", "fault"), "hang.lua": ("0", "hang"),
        "mine.lua": ("0", "ok"), "syntax.lua": ("0", "error")}
for r, n in zip(rows, names):
    assert (r["pass"], r["runs_verdict"]) == want[n], (n, r["pass"], r["runs_verdict"])
subs = doc["submissions"]
assert [s["file"].rsplit("/", 1)[1] for s in subs] == names and doc["submissions_passed"] == 1, doc
for r, s in zip(rows, subs):
    for c in s["criteria"]:
        assert r[c["name"] + "_verdict"] == c["verdict"], (s["file"], c["name"])
assert float(rows[0]["heave_vs_passive_ci95_hi"]) < 0
assert "better.lua                       PASS" in table and "syntax.lua                       FAIL   runs error" in table, table
PY
fi

# --- bad input: exit 2, one line, nothing written --------------------------
expect 2 'the labs with a rubric are 3, 6, 7' -- grade 4 tests/grade/better.lua
expect 2 'no such file or folder' -- grade 7 "$tmp/none.lua"
expect 2 'a submission is a .lua file' -- grade 7 README.md
expect 2 'no .lua file in the folder' -- grade 7 docs/figures
expect 2 '--seeds: 1 is out of range' -- grade 7 tests/grade/better.lua --seeds 1
expect 2 'the grader sets the controllers' -- grade 7 tests/grade/better.lua --set controllers=passive
expect 2 'road.speed' -- grade 7 tests/grade/better.lua --set road.speed=-3 --csv "$tmp/bad.csv"
[ -e "$tmp/bad.csv" ] && fail "a refused grade left its CSV"
expect 2 'that is a submission' -- grade 7 tests/grade/better.lua --csv tests/grade/better.lua
if [ -n "$(ls -A "$TMPDIR")" ]; then fail "copies left behind: $(ls -A "$TMPDIR")"
else echo "ok  no copy of a submission is left behind"
fi
finish
