#!/usr/bin/env bash
# tune_all.sh -- redo the gains shipped in scenarios/gains/ (docs/controllers.md).
# Each controller is tuned on its scenario's road by `cablab tune` with the
# "max" objective: the worst of the heave, pitch and roll RMS ratios to the
# reference, passive for pid and fuzzy_pid, clipped skyhook for mpc (J < 1
# then beats skyhook on every axis).
# CONTROLLERS="mpc" redoes one controller only; EVALS sets the simulations each.
set -euo pipefail
cd "$(dirname "$0")/.."
cablab=./build/src/app/cablab
evals=${EVALS:-80}
controllers=${CONTROLLERS:-pid fuzzy_pid mpc}
for case in class_a class_b bump; do
  scenario=scenarios/paper_$case.lua
  [ "$case" = bump ] && dur=5 || dur=15
  for ctrl in $controllers; do
    ref=passive
    [ "$ctrl" = mpc ] && ref=plugins/skyhook.lua
    "$cablab" tune "$scenario" --controller "$ctrl" --objective max --reference "$ref" --evaluations "$evals" \
      --set duration=$dur --out "scenarios/gains/${case}_${ctrl}.lua"
  done
done
