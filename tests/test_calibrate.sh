#!/usr/bin/env bash
# test_calibrate.sh -- `cablab calibrate` and the shipped default truck:
#   - the plain command of the README, given only the two training points of
#     the paper's road test, writes the shipped lua/vehicles/validated.lua
#     again (every fitted number to 1e-6), and the default truck is that set;
#   - on 16 roads the fit never saw, the set reaches A_c >= 95 % at both
#     training points;
#   - four calibrations on disjoint sets of roads agree within their
#     reported uncertainty, and none ends on a bound;
#   - a poor fit (the literally read truck, whose RMS grows with speed as
#     the road test's does not) is reported, and --strict exits 1 and
#     writes nothing.
# No expected figure is typed in: the comparisons are between runs and
# against the accuracy the road test asks for.
#
# usage: test_calibrate.sh CABLAB   (run from the source root)
set -u
. "$(dirname "$0")/shlib.sh" "$@"
cablab=$(cd "$(dirname "$cablab")" && pwd)/$(basename "$cablab")   # one check runs elsewhere

M20=0.26183
M60=0.45766
pts=(--ruler-mm 3 --point 20:$M20 --point 60:$M60)

# ---- the plain command reproduces the shipped set -------------------------
"$cablab" calibrate "${pts[@]}" --out "$tmp/plain.lua" --json >"$tmp/plain.json" 2>"$tmp/progress" ||
    { fail "calibrate: exit $?: $(tail -3 "$tmp/progress")"; exit 1; }
python3 - lua/vehicles/validated.lua "$tmp/plain.lua" <<'EOF' || fail "the plain calibrate does not write the shipped set"
import re, sys
def body(path):
    t = open(path).read()
    return dict(re.findall(r"^\s+(\w+) = ([-0-9.e+]+),", t, re.M))
shipped, plain = body(sys.argv[1]), body(sys.argv[2])
ok = shipped.keys() == plain.keys() and len(shipped) > 0
for k in sorted(shipped):
    a, b = float(shipped[k]), float(plain.get(k, "nan"))
    same = abs(a - b) <= 1e-6 * abs(a)
    ok = ok and same
    print("%s  %s: shipped %.10g, plain calibrate %.10g" % ("ok " if same else "BAD", k, a, b))
sys.exit(0 if ok else 1)
EOF
# the default truck is the shipped set: a run on each rides the same
printf 'return cablab.scenario { duration = 3, vehicle = "validated" }\n' >"$tmp/set.lua"
printf 'return cablab.scenario { duration = 3 }\n' >"$tmp/def.lua"
rms() { (cd "$tmp" && "$cablab" run "$1" --json) | python3 -c "import json,sys; print(json.load(sys.stdin)['results'][0]['rms'])"; }
rs=$(rms set.lua) rd=$(rms def.lua)
[ -n "$rs" ] && [ "$rs" = "$rd" ] && echo "ok  the default truck rides as lua/vehicles/validated.lua: $rd" ||
    fail "the default truck is not lua/vehicles/validated.lua: $rd against $rs"

# ---- accuracy on roads the fit never saw ----------------------------------
for point in 20:$M20 60:$M60; do
    acc=$("$cablab" validate --vehicle validated --measured-rms ${point#*:} --speed ${point%%:*} --ruler-mm 3 \
          --seeds 16 --seed 101 --json | python3 -c "import json,sys; print(json.load(sys.stdin)['accuracy_pct'])")
    python3 -c "import sys; sys.exit(0 if $acc >= 95 else 1)" &&
        echo "ok  validated at ${point%%:*} km/h on roads 101-116: A_c $acc %" ||
        fail "validated at ${point%%:*} km/h on roads 101-116: A_c $acc % < 95 %"
done

# ---- four disjoint sets of roads ------------------------------------------
for s in 1 9 17 25; do
    "$cablab" calibrate "${pts[@]}" --seeds 8 --seed $s --duration 30 --out "$tmp/d$s.lua" --json \
        >"$tmp/d$s.json" 2>/dev/null || fail "calibrate on roads $s-$((s + 7)): exit $?"
done
python3 - "$tmp"/d1.json "$tmp"/d9.json "$tmp"/d17.json "$tmp"/d25.json <<'EOF' ||
import itertools, json, math, sys
fits = [json.load(open(p)) for p in sys.argv[1:]]
ok = True
for f, p in zip(fits, sys.argv[1:]):
    for q in f["fitted"]:
        print("    roads from %2d: %s %.4f (ln sd %.3f)%s" % (f["seed"], q["name"], q["value"], q["sd"],
              "  ON ITS BOUND" if q["on_bound"] else ""))
        ok = ok and not q["on_bound"]
for a, b in itertools.combinations(fits, 2):
    for qa, qb in zip(a["fitted"], b["fitted"]):
        d = abs(math.log(qa["value"] / qb["value"]))
        tol = math.hypot(qa["sd"], qb["sd"])
        ok = ok and d <= tol
        print("%s  %s: roads from %d against %d differ by %.3f in ln, within their combined sd %.3f" % (
            "ok " if d <= tol else "BAD", qa["name"], a["seed"], b["seed"], d, tol))
sys.exit(0 if ok else 1)
EOF
    fail "calibrations on disjoint roads disagree beyond their uncertainty, or one ends on a bound"

# ---- a poor fit is said, and --strict refuses it --------------------------
poor=("${pts[@]}" --vehicle paper_literal --sensor 0,0 --coherence pade --seeds 2 --duration 10 --evaluations 12)
"$cablab" calibrate "${poor[@]}" --out "$tmp/poor.lua" >/dev/null 2>"$tmp/poor.err"
rc=$?
[ $rc -eq 0 ] && grep -q "warning: a poor fit" "$tmp/poor.err" && [ -s "$tmp/poor.lua" ] &&
    echo "ok  the literal truck's fit is reported poor: $(grep -v warning "$tmp/poor.err" | head -1)" ||
    fail "a poor fit without --strict: exit $rc, $(cat "$tmp/poor.err")"
"$cablab" calibrate "${poor[@]}" --strict --out "$tmp/strict.lua" >/dev/null 2>"$tmp/strict.err"
rc=$?
[ $rc -eq 1 ] && [ ! -e "$tmp/strict.lua" ] && grep -q "nothing is written" "$tmp/strict.err" &&
    echo "ok  --strict: exit 1, nothing written" ||
    fail "a poor fit with --strict: exit $rc, file $( [ -e "$tmp/strict.lua" ] && echo written || echo absent)"
finish
