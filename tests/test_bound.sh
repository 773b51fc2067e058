#!/usr/bin/env bash
# test_bound.sh -- `cablab bound` and `run --bound` as a user runs them:
# the JSON document holds the lane "bound" among the results with its
# solve and each controller's share of the possible reduction, consistent
# with the RMS figures of the same document; the table prints the shares;
# with --below the ceilings are the named controller's figures less the
# margin, and "met" says what the replayed figures say; bad options and
# actuators the bound cannot model are refused with exit 2.
#
# usage: test_bound.sh CABLAB   (run from the source root, where scenarios/ is)
set -u
. "$(dirname "$0")/shlib.sh" "$@"

quick=(--set controllers=passive,pid,plugins/skyhook.lua)

# check FILE: the Python check of a JSON document with a bound lane
check() {
    python3 - "$1" <<'PY' || fail "the JSON of $1"
import json, sys
doc = json.load(open(sys.argv[1]))
res = {r["controller"]: r for r in doc["results"]}
assert "bound" in res and "passive" in res, sorted(res)
b = res["bound"]["bound"]
assert abs(b["objective_replayed"] - b["objective_predicted"]) <= 0.01 * b["objective_predicted"], b
p = res["passive"]["rms"]
j = sum(res["bound"]["rms"][a] / p[a] for a in ("heave", "pitch", "roll")) / 3
assert abs(j - b["objective_replayed"]) < 1e-9, (j, b)
shares = {s["controller"]: s for s in b["share"]}
assert set(shares) == set(res) - {"passive", "bound"}, shares
for name, s in shares.items():
    for a in ("heave", "pitch", "roll"):
        want = (p[a] - res[name]["rms"][a]) / (p[a] - res["bound"]["rms"][a])
        # the document's numbers have 10 digits: the ratio of two differences of them less
        assert abs(s[a] - want) < 1e-6 * max(1, abs(want)), (name, a, s[a], want)
    jc = sum(res[name]["rms"][a] / p[a] for a in ("heave", "pitch", "roll")) / 3
    assert b["objective_replayed"] < jc, (name, jc, b["objective_replayed"])
print("ok  bound J %.4f below every controller, shares as the RMS say" % b["objective_replayed"])
PY
}

if "$cablab" bound scenarios/paper_class_a.lua --window 0.5:2 --iterations 20 --json "${quick[@]}" \
    >"$tmp/bound.json" 2>"$tmp/err"; then check "$tmp/bound.json"
else fail "bound --json: $(cat "$tmp/err")"; fi

if "$cablab" run scenarios/paper_class_a.lua --bound --json --set duration=2 "${quick[@]}" \
    >"$tmp/run.json" 2>"$tmp/err"; then check "$tmp/run.json"
else fail "run --bound --json: $(cat "$tmp/err")"; fi

if "$cablab" bound scenarios/paper_bump.lua --window 0.5:2 --iterations 5 --axes heave "${quick[@]}" \
    >"$tmp/table" 2>"$tmp/err"; then
    grep -q "share of the possible reduction" "$tmp/table" && grep -q "^  skyhook " "$tmp/table" \
        && grep -q "over heave)" "$tmp/table" && grep -q "iterations (stopped at the iteration cap)" "$tmp/table" \
        && echo "ok  the table prints the shares and how the solve ended" \
        || fail "bound's table: $(cat "$tmp/table")"
else fail "bound --axes heave: $(cat "$tmp/err")"; fi

# 3 s: 12000 multipliers, where MUMPS's automatic ordering of the dense
# ceiling rows outgrew the contained process's memory after one iteration
if "$cablab" bound scenarios/paper_class_a.lua --window 0.5:3 --iterations 20 --json --below skyhook --margin 5 \
    "${quick[@]}" >"$tmp/ceil.json" 2>"$tmp/err"; then
    check "$tmp/ceil.json"
    python3 - "$tmp/ceil.json" <<'PY' || fail "the ceilings of bound --below skyhook --margin 5"
import json, sys
doc = json.load(open(sys.argv[1]))
res = {r["controller"]: r for r in doc["results"]}
c = res["bound"]["bound"]["ceilings"]
assert res["bound"]["bound"]["iterations"] > 10, res["bound"]["bound"]["iterations"]
assert res["bound"]["bound"]["solver_status"] == "stopped at the iteration cap", res["bound"]["bound"]["solver_status"]
assert c["below"] == ["skyhook"] and c["margin_pct"] == 5, c
figs = {f["figure"]: f for f in c["figures"]}
assert sorted(figs) == ["heave", "pitch", "roll"], figs
for a, f in figs.items():
    assert abs(f["ceiling"] - 0.95 * res["skyhook"]["rms"][a]) < 1e-9 * f["ceiling"], (a, f)
    assert abs(f["replayed"] - res["bound"]["rms"][a]) < 1e-9 * f["replayed"], (a, f)
    assert abs(f["predicted"] - f["replayed"]) < 0.01 * f["replayed"], (a, f)
met = all(f["replayed"] <= f["ceiling"] * (1 + 1e-4) for f in figs.values())
assert c["met"] == met, (c["met"], figs)
print("ok  ceilings 5 %% below skyhook, met %s as the replay says" % met)
PY
else fail "bound --below: $(cat "$tmp/err")"; fi

a=scenarios/paper_class_a.lua
expect 2 "is not a controller of the run" -- bound $a --window 0:1 --below skyhook,nosuch --set controllers=passive,plugins/skyhook.lua
expect 2 "give --below too" -- bound $a --margin 5
expect 2 "too long a list" -- bound $a --window 0:1 --below "$(printf 'skyhook,%.0s' $(seq 80))skyhook"
expect 2 "--margin" -- bound $a --below pid --margin 120
expect 2 "T1 must come after T0" -- bound $a --window 3:1
expect 2 "--window" -- bound $a --window 3
expect 2 "--window" -- bound $a --window a:2
expect 2 "the run lasts 30 s" -- bound $a --window 1:40
expect 2 "whole number of steps" -- bound $a --grid 1.5
expect 2 "not an axis" -- bound $a --axes heave,yaw
expect 2 "--iterations" -- bound $a --iterations -1
expect 2 "not semi-active" -- bound $a --window 0:1 --set actuator.mode=active
expect 2 "lag 0" -- bound $a --window 0:1 --set actuator.lag=0.01
expect 2 "--plot" -- bound $a --plot out.txt
expect 2 "not with --jsonl" -- run $a --bound --jsonl
expect 2 "which scenario" -- bound
finish
