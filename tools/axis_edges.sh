#!/usr/bin/env bash
# axis_edges.sh -- how far the MPC can take each cab axis alone, against the
# better of clipped skyhook and clipped LQR (docs/controllers.md, "Where the
# trade-off lies").
#
# For every paper road and axis, `cablab tune --axes AXIS` retunes the MPC's
# weights (q_acc, q_vel, r; q_iso off) on that axis alone, from the shipped
# gains, on the tuning stretch of road (15 s, the bump 5 s).  The tuned
# weights then drive the scenario's own run, and the table gives each axis's
# RMS as a percentage of the better reference's on that axis: the
# column of the tuned axis is the edge, the others what it cost them.
# EVALS sets the simulations per tuning (default 150); OUT keeps the gains.
set -euo pipefail
cd "$(dirname "$0")/.."
cablab=./build/src/app/cablab
evals=${EVALS:-150}
out=${OUT:-$(mktemp -d)}
refs=plugins/skyhook.lua,plugins/lqr.lua
printf '%-8s %-6s %9s %9s %9s\n' road axis heave pitch roll
for case in class_a class_b bump; do
  scenario=scenarios/paper_$case.lua
  axes="heave pitch roll"
  if [ "$case" = bump ]; then dur=5 tune_dur=5 axes="heave pitch"; else dur=30 tune_dur=15; fi
  for axis in $axes; do
    gains=$out/${case}_$axis.lua
    "$cablab" tune "$scenario" --controller mpc --objective max --reference "$refs" --axes "$axis" \
      --param mpc.q_acc --param mpc.q_vel --param mpc.r --set mpc.q_iso=0,0,0 \
      --evaluations "$evals" --set duration=$tune_dur --out "$gains" 2>/dev/null
    # the tuned table as --set options: q_acc = { a, b, c }, -> mpc.q_acc=a,b,c
    mapfile -t sets < <(python3 -c '
import re, sys
for key, value in re.findall(r"^  (\w+) = (\{[^}]*\}|[^,\n]+),$", open(sys.argv[1]).read(), re.M):
    print("--set"); print("mpc.%s=%s" % (key, value.strip("{} ").replace(" ", "")))' "$gains")
    "$cablab" run "$scenario" --json --set duration=$dur --set "controllers=mpc,$refs" \
      --set mpc.q_iso=0,0,0 "${sets[@]}" >"$out/${case}_$axis.json"
    python3 - "$out/${case}_$axis.json" "$case" "$axis" <<'EOF'
import json, sys
d = json.load(open(sys.argv[1]))
r = {x["controller"]: x["rms"] for x in d["results"]}
cells = []
for a in ("heave", "pitch", "roll"):
    best = min(r["skyhook"][a], r["lqr"][a])
    cells.append("%+8.1f%%" % (100 * (r["mpc"][a] / best - 1)) if best > 1e-9 else "%9s" % "-")
print("%-8s %-6s %s" % (sys.argv[2], sys.argv[3], " ".join(cells)))
EOF
  done
done
