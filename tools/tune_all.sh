#!/usr/bin/env bash
# tune_all.sh -- redo the gains shipped in scenarios/gains/ (docs/controllers.md).
# Each controller is tuned on its scenario's road by `cablab tune` with the
# "max" objective: the worst of the heave, pitch and roll RMS ratios to the
# reference.  pid and fuzzy_pid are tuned against passive, on the raw and
# the ISO 2631 weighted axes (--iso), so no gain buys raw RMS above the
# band the weightings keep; mpc against the
# better of clipped skyhook and LQR on each axis, and with --iso also
# against passive's ISO 2631 weighted heave, pitch and roll, so J < 1 beats
# both rivals on every axis without giving up the ride as weighted.
# The mpc also tunes its ISO weights q_iso (from the gains file's values), and
# gets 300 simulations: ten weights take more than the PID's two.
# CONTROLLERS="mpc" redoes one controller only; EVALS sets the simulations each.
set -euo pipefail
cd "$(dirname "$0")/.."
cablab=${CABLAB:-./build/src/app/cablab}   # CABLAB: a copy, so a rebuild meanwhile changes nothing
evals=${EVALS:-}
controllers=${CONTROLLERS:-pid fuzzy_pid mpc}
for case in class_a class_b bump; do
  scenario=scenarios/paper_$case.lua
  [ "$case" = bump ] && dur=5 || dur=15
  for ctrl in $controllers; do
    against=(--reference passive --iso)
    n=${evals:-80}
    if [ "$ctrl" = mpc ]; then
      against=(--reference plugins/skyhook.lua,plugins/lqr.lua --iso
               --param mpc.q_acc --param mpc.q_vel --param mpc.r --param mpc.q_iso)
      n=${evals:-300}
    fi
    "$cablab" tune "$scenario" --controller "$ctrl" --objective max "${against[@]}" --evaluations "$n" \
      --set duration=$dur --out "scenarios/gains/${case}_${ctrl}.lua"
  done
done
