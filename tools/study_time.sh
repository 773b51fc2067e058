#!/usr/bin/env bash
# study_time.sh -- how long the paper's study takes on this machine: the
# three paper roads, SEEDS seeds each (default 100: 300 runs), every
# controller of each scenario in one run, JOBS runs at a time (default 2),
# the JSON lines thrown away.  Prints the wall time and the CPU time
# (user + sys of every run), which a machine shared with other work
# disturbs less than the wall time, with the load average before and after
# (docs/batch.md).
#   tools/study_time.sh                 the study as shipped
#   FAST=false tools/study_time.sh      the MPC's old path: its old loops, every
#                                       re-solve linearised, a move a step
#                                       (mpc.fast=false mpc.relinearise=1
#                                       mpc.moves=0)
#   SEEDS=10 tools/study_time.sh        a tenth of it
#   CABLAB=build/src/app/cablab-copy tools/study_time.sh
#                                       a copy of the program, so that a rebuild
#                                       meanwhile does not change it (beside the
#                                       original: it finds plugins/ from there)
set -euo pipefail
cd "$(dirname "$0")/.."
cablab=${CABLAB:-./build/src/app/cablab}
seeds=${SEEDS:-100}
jobs=${JOBS:-2}
fast=${FAST:-true}
# the old path is today's fast path's reference: the plain loops, a
# linearisation of the plan every re-solve, a move a step; otherwise the
# scenarios' own
mpc=()
[ "$fast" = false ] && mpc=(--set mpc.fast=false --set mpc.relinearise=1 --set mpc.moves=0)
[ -x "$cablab" ] || { echo "study_time.sh: build first (ninja -C build)" >&2; exit 2; }
echo "cpu: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ *//'), $(nproc) cores"
echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg)"
TIMEFORMAT='%R %U %S'
t=$( { time for road in class_a class_b bump; do
         "$cablab" run "scenarios/paper_$road.lua" --jsonl --seeds "$seeds" -j "$jobs" \
           "${mpc[@]}" > /dev/null
       done; } 2>&1 )
read -r wall user sys <<< "$t"
echo "load average after:  $(cut -d' ' -f1-3 /proc/loadavg)"
awk -v w="$wall" -v u="$user" -v s="$sys" -v n=$((3 * seeds)) -v j="$jobs" -v f="$fast" 'BEGIN {
  printf "%d runs, -j %d, fast=%s: wall %.1f s, CPU %.1f s (user %.1f + sys %.1f)\n", n, j, f, w, u + s, u, s }'
