#!/usr/bin/env bash
# test_calibrate.sh -- `cablab calibrate` from the spec's defaults, given
# only the two training points of the paper's road test, redoes a set at
# least as good as the shipped paper_calibrated: A_c >= 95 % at both
# points, every fitted value inside its bounds, and validate --vehicle on
# the written file sees the same accuracy.  The sensor and coherence are
# those the shipped set records.  The wall time is printed (a figure, not a
# pass condition: timed tests fail on a loaded machine).
#
# usage: test_calibrate.sh CABLAB   (run from the source root)
set -u
. "$(dirname "$0")/shlib.sh" "$@"

set_file=lua/vehicles/paper_calibrated.lua
# what the shipped set was fitted with, read from its record
read -r sensor coherence < <(python3 - $set_file <<'EOF'
import re, sys
t = open(sys.argv[1]).read()
x, y = re.search(r"sensor = \{([-0-9.e+]+), ([-0-9.e+]+)\}", t).groups()
print("%s,%s %s" % (x, y, re.search(r'coherence = "(\w+)"', t).group(1)))
EOF
)
start=$(date +%s.%N)
"$cablab" calibrate --ruler-mm 3 --point 20:0.26183 --point 60:0.45766 --sensor "$sensor" \
    --coherence "$coherence" --out "$tmp/fit.lua" --json >"$tmp/out.json" 2>"$tmp/progress" ||
    { fail "calibrate: exit $?: $(tail -3 "$tmp/progress")"; exit 1; }
end=$(date +%s.%N)
python3 - "$tmp/out.json" "$start" "$end" <<'EOF' || fail "the calibration from the defaults is not good enough"
import json, sys
d = json.load(open(sys.argv[1]))
ok = True
for p in d["points"]:
    print("%s  %g km/h: measured %.5f, simulated %.5f, A_c %.2f %%" % ("ok " if p["accuracy_pct"] >= 95 else "BAD",
          p["speed_kmh"], p["measured_rms"], p["simulated_rms"], p["accuracy_pct"]))
    ok = ok and p["accuracy_pct"] >= 95
for f in d["fitted"]:
    inside = f["lo"] <= f["value"] <= f["hi"]
    print("%s  %s = %g (start %g, bounds %g-%g)" % ("ok " if inside else "BAD", f["name"], f["value"], f["start"],
                                                    f["lo"], f["hi"]))
    ok = ok and inside
print("    %d evaluations, %.0f s wall time" % (d["evaluations"], float(sys.argv[3]) - float(sys.argv[2])))
sys.exit(0 if ok else 1)
EOF
for point in 20:0.26183 60:0.45766; do
    acc=$("$cablab" validate --vehicle "$tmp/fit.lua" --measured-rms ${point#*:} --speed ${point%%:*} --ruler-mm 3 --json |
          python3 -c "import json,sys; print(json.load(sys.stdin)['accuracy_pct'])")
    python3 -c "import sys; sys.exit(0 if $acc >= 95 else 1)" &&
        echo "ok  validate --vehicle on the new set at ${point%%:*} km/h: A_c $acc %" ||
        fail "validate --vehicle on the new set at ${point%%:*} km/h: A_c $acc %"
done
finish
