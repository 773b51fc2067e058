#!/usr/bin/env bash
# test_model_selection.sh -- `cablab validate --report`, on few short roads
# (the criterion, not the figures, is under test):
#   - every reading of the paper's open choices is a row, and the paper's
#     literal reading (row 0: tire in mm, inertias as printed, pade, sensor
#     at the centre) is refused for its tire;
#   - only plausible rows are calibrated, and every one of them has its fit
#     checked on the check roads;
#   - the chosen row is the one the stated criterion picks: recomputed here
#     from the rows, the highest lower check-road A_c after calibration
#     among the plausible rows whose fit is not poor;
#   - the figure is drawn; overlapping fit and check roads are refused.
#
# usage: test_model_selection.sh CABLAB   (run from the source root)
set -u
. "$(dirname "$0")/shlib.sh" "$@"

small=(--seeds 2 --duration 6 --fit-seeds 2 --fit-duration 6)
"$cablab" validate --report "${small[@]}" --json >"$tmp/r.json" 2>"$tmp/progress" ||
    { fail "validate --report: exit $?: $(tail -3 "$tmp/progress")"; exit 1; }
python3 - "$tmp/r.json" <<'EOF' || fail "the report's choice is not its criterion's"
import itertools, json, sys
d = json.load(open(sys.argv[1]))
rows = d["candidates"]
ok = True
def check(cond, what):
    global ok
    ok = ok and cond
    print("%s  %s" % ("ok " if cond else "BAD", what))
readings = {(r["tire"], r["inertia"], r["coherence"], r["sensor"]) for r in rows}
check(len(readings) == len(rows) == 2 * 4 * 3 * 2, "%d candidates, each reading against every other" % len(rows))
lit = rows[0]
check((lit["tire"], lit["inertia"], lit["coherence"], lit["sensor"]) == ("mm", "paper", "pade", "centre")
      and lit["implausible"] == "tire stiffness",
      "row 0 is the literal reading, refused for its tire (%.2f MN/m, %.1f mm)" % (
          lit["tire_stiffness_front"] / 1e6, lit["tire_deflection_front_mm"]))
check(all(r["calibrated"] == (r["implausible"] is None) for r in rows), "exactly the plausible rows are calibrated")
check(all(len(r["fitted"]) == len(r["typical"]) for r in rows if r["calibrated"]), "each fit checked at every point")
def score(r):
    return min(p["accuracy_pct"] for p in r["fitted"])
eligible = [i for i, r in enumerate(rows) if r["calibrated"] and r["poor"] == 0]
best = max(eligible, key=lambda i: score(rows[i])) if eligible else None
check(d["chosen"] == best, "chosen %s, the criterion gives %s%s" % (
    d["chosen"], best, "" if best is None else " (score %.1f %%)" % score(rows[best])))
for i in eligible:
    check(abs(rows[i]["score"] - score(rows[i])) < 1e-9, "row %d: its score is its lower check-road A_c" % i)
sys.exit(0 if ok else 1)
EOF

"$cablab" validate --report "${small[@]}" --plot "$tmp/sel.png" >/dev/null 2>"$tmp/err" && [ -s "$tmp/sel.png" ] &&
    echo "ok  --plot draws the figure" || fail "validate --report --plot: $(tail -2 "$tmp/err")"
"$cablab" validate --report --seeds 4 --seed 3 --fit-seeds 4 --fit-seed 1 >/dev/null 2>"$tmp/err"
rc=$?
[ $rc -eq 2 ] && grep -q "overlap" "$tmp/err" && echo "ok  2  $(cat "$tmp/err")" ||
    fail "overlapping roads: exit $rc, $(cat "$tmp/err")"
finish
