#!/usr/bin/env bash
# bound_tables.sh -- the tables of docs/controllers.md, "The semi-active
# bound": for every paper road, passive, each shipped controller and the
# bound per axis (RMS of cab heave, pitch and roll acceleration), with each
# controller's share of the possible reduction, (passive - it) /
# (passive - bound).  The bound is `cablab bound` on the whole road (the
# objective of `cablab tune`, all three axes), and with AXES=1 also the
# bound of each axis alone (--axes AXIS), the most a damper schedule can
# take off that axis whatever the others do, with each controller's share
# of that room ("alone").  With BELOW=NAMES (and MARGIN=PCT, default 5)
# also the solve with every axis under a ceiling PCT below the best of
# those controllers (--below), and a line saying whether it met them.
#
#   tools/bound_tables.sh            # markdown on stdout
#   ITER=300 AXES=1 tools/bound_tables.sh
#   WINDOW=1:11 tools/bound_tables.sh   # a stretch of the random roads
#                                       # (the bump's 5 s run stays whole)
#   BELOW=skyhook,lqr MARGIN=5 ...      # can a schedule be 5 % below both?
#   OUT=DIR KEEP=1 ...                  # reuse the JSON already in DIR
#                                       # (its axes-alone solves included)
#   CABLAB=build/src/app/cablab-copy ...
#                                       # a copy of the program, so that a
#                                       # rebuild meanwhile does not change it
#                                       # (beside the original: it finds
#                                       # plugins/ from there)
#
# Nothing here knows which truck: the scenarios decide, so the tables follow
# a change of the default vehicle by running this again.
set -euo pipefail
cd "$(dirname "$0")/.."
cablab=${CABLAB:-./build/src/app/cablab}
[ -x "$cablab" ] || { echo "bound_tables.sh: build first (ninja -C build)" >&2; exit 2; }
iter=${ITER:-300}
out=${OUT:-$(mktemp -d)}
ctrls=controllers=passive,pid,fuzzy_pid,mpc,plugins/skyhook.lua,plugins/lqr.lua
for case in class_a class_b bump; do
  scenario=scenarios/paper_$case.lua
  runs=("$out/$case.json") window=()
  [ -n "${WINDOW:-}" ] && [ "$case" != bump ] && window=(--window "$WINDOW")
  solve() {   # solve FILE [OPTION...]: cablab bound into FILE, unless KEEP=1 and it is there
    local file=$1
    shift
    [ "${KEEP:-0}" = 1 ] && [ -s "$file" ] && return
    "$cablab" bound "$scenario" --json --iterations "$iter" "${window[@]}" --set "$ctrls" "$@" >"$file"
  }
  solve "$out/$case.json"
  if [ "${AXES:-0}" = 1 ]; then
    axes="heave pitch roll"
    [ "$case" = bump ] && axes="heave pitch"    # both tracks alike: no roll
    for axis in $axes; do
      solve "$out/${case}_$axis.json" --axes "$axis"
    done
  fi
  below=$out/${case}_below.json
  [ -n "${BELOW:-}" ] && solve "$below" --below "$BELOW" --margin "${MARGIN:-5}"
  # the axes alone: whatever of them OUT holds (AXES=1 solved them now)
  for axis in heave pitch roll; do
    [ -s "$out/${case}_$axis.json" ] && runs+=("$out/${case}_$axis.json")
  done
  [ -s "$below" ] || below=
  python3 - "$scenario" "$below" "${runs[@]}" <<'PY'
import json, sys
scenario, below, main, *single = sys.argv[1:]
doc = json.load(open(main))
res = {r["controller"]: r for r in doc["results"]}
axes = ("heave", "pitch", "roll")
p, b = res["passive"]["rms"], res["bound"]["rms"]
info = res["bound"]["bound"]
alone, alone_info = {}, {}
for f in single:
    d = {r["controller"]: r for r in json.load(open(f))["results"]}
    a = d["bound"]["bound"]["axes"][0]
    alone[a], alone_info[a] = d["bound"]["rms"][a], d["bound"]["bound"]
def share(v, a, lim):
    """(passive - v) / (passive - lim) on axis a, or - without room"""
    return "-" if lim is None or p[a] - lim < 1e-9 else "%.0f %%" % (100 * (p[a] - v) / (p[a] - lim))
print("\n%s (%s), %g s counted from %g s:\n" % (doc["scenario"]["name"], scenario,
      doc["scenario"]["duration"] - doc["scenario"].get("settle", 0), doc["scenario"].get("settle", 0)))
print("| | heave m/s^2 | share | alone | pitch rad/s^2 | share | alone | roll rad/s^2 | share | alone |")
print("|---|---|---|---|---|---|---|---|---|---|")
def cell(name, a):
    v = res[name]["rms"][a]
    if p[a] < 1e-9 or name == "passive":
        return "%.4f | - | -" % v
    if name == "bound":
        return "%.4f (%+.0f %%) | - | %s" % (v, -100 * (p[a] - v) / p[a], share(v, a, alone.get(a)))
    return "%.4f (%+.0f %%) | %s | %s" % (v, -100 * (p[a] - v) / p[a], share(v, a, b[a]), share(v, a, alone.get(a)))
for name in res:
    if name != "bound":
        print("| %s | %s |" % (name, " | ".join(cell(name, a) for a in axes)))
print("| **bound** | %s |" % " | ".join(cell("bound", a) for a in axes))
if alone:
    print("| bound of the axis alone | %s |" % " | ".join(
        ("%.4f (%+.0f %%) | - | -" % (alone[a], -100 * (p[a] - alone[a]) / p[a])) if a in alone else "- | - | -"
        for a in axes))
def solve_line(i):
    several = i.get("starts", []) if len(i.get("starts", [])) > 1 else []
    starts = ", ".join("%s %.4f" % (s["controller"], s["objective_scout"]) for s in several)
    return ("J = %.4f replayed (%.4f predicted), from %s (J %.4f)%s; %d multipliers%s, %d Ipopt iterations, %.0f s CPU"
            % (i["objective_replayed"], i["objective_predicted"], i["start"], i["objective_start"],
               " of the starts %s after %g iterations each" % (starts, i["scout_iterations"]) if starts else "",
               i["multipliers"], " (left and right tied)" if i.get("tracks_tied") else "", i["iterations"],
               i["solve_cpu_s"]))
print("\nBound: %s." % solve_line(info))
for a in axes:
    if a in alone_info:
        print("%s alone: %s." % (a.capitalize(), solve_line(alone_info[a])))
if below:
    d = {r["controller"]: r for r in json.load(open(below))["results"]}["bound"]["bound"]
    c = d["ceilings"]
    figs = ", ".join("%s %.4f (ceiling %.4f, %+.1f %%)" % (f["figure"], f["replayed"], f["ceiling"],
                     100 * (f["replayed"] / f["ceiling"] - 1)) for f in c["figures"])
    print("%g %% below the better of %s on every axis: %s; %s. %s."
          % (c["margin_pct"], " and ".join(c["below"]), "met" if c["met"] else "not met", figs, solve_line(d)))
PY
done
