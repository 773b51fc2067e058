#!/usr/bin/env bash
# test_paper_ride.sh -- on every paper road, every controller with shipped
# gains (pid, fuzzy_pid, mpc: scenarios/gains/) rides below the passive
# truck on every axis of the 0.5-15 Hz band and of the ISO 2631 weightings
# (Wk heave, We pitch and roll): the figures that leave out wheel hop above
# the band, so that no shipped gain wins by content a seated driver does
# not feel as ride.  The skyhook plugin's hand-set reference gain is not
# tuned and is not held to it.  Axes where passive has no motion (a bump on
# both tracks has no roll) are skipped.
#
# usage: test_paper_ride.sh CABLAB   (run from the source root)
set -u
. "$(dirname "$0")/shlib.sh" "$@"

for s in scenarios/paper_class_a.lua scenarios/paper_class_b.lua scenarios/paper_bump.lua; do
    "$cablab" run "$s" --json >"$tmp/run.json" 2>"$tmp/err" || { fail "$s: exit $?: $(cat "$tmp/err")"; continue; }
    python3 - "$tmp/run.json" "$s" <<'PY' || fail "$s: a controller is not below passive on a band-limited or weighted axis"
import json, sys
d = json.load(open(sys.argv[1]))
res = {r["controller"]: r for r in d["results"]}
p = res["passive"]
views = (("rms_band", ("heave", "pitch", "roll")), ("iso2631", ("heave_wk", "pitch_we", "roll_we")))
ok = True
for name, r in res.items():
    if name not in ("pid", "fuzzy_pid", "mpc"):
        continue
    for group, keys in views:
        for k in keys:
            if p[group][k] < 1e-9:
                continue
            below = r[group][k] < p[group][k]
            ok = ok and below
            print("%s  %s: %s %s.%s %.4f, passive %.4f (%+.0f %%)" % ("ok " if below else "BAD", sys.argv[2], name,
                  group, k, r[group][k], p[group][k], 100 * (r[group][k] / p[group][k] - 1)))
sys.exit(0 if ok else 1)
PY
done
finish
