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
# The mpc also tunes its ISO weights q_iso (from the gains file's values).
# Its rounds differ by road: on class A, 200 simulations each on four 10 s
# roads (seeds 1-4: gains that hold over roads, not one road's); on the bump
# (one road whatever the seed) 200 of 5 s; on class B 120 on twenty 10 s
# roads, seeds 101-120, none of the 20 the docs compare over (its roll
# varies from road to road more than four roads average out;
# docs/controllers.md, "Reached, and not").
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
    rounds=(--set duration=$dur)
    if [ "$ctrl" = mpc ]; then
      against=(--reference plugins/skyhook.lua,plugins/lqr.lua --iso
               --param mpc.q_acc --param mpc.q_vel --param mpc.r --param mpc.q_iso)
      case $case in
        class_a) n=${evals:-200} rounds=(--seeds 4 --set duration=10) ;;
        bump) n=${evals:-200} ;;
        class_b) n=${evals:-120} rounds=(--seeds 20 --set road.seed=101 --set duration=10) ;;
      esac
    fi
    "$cablab" tune "$scenario" --controller "$ctrl" --objective max "${against[@]}" --evaluations "$n" \
      "${rounds[@]}" --out "scenarios/gains/${case}_${ctrl}.lua"
  done
done
