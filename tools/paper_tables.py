#!/usr/bin/env python3
"""paper_tables.py -- the results tables of docs/controllers.md, regenerated.

Runs `cablab run SCENARIO --json` on each scenario (default: the paper's
three cases on the default truck) and prints, per scenario, one markdown
table: every controller's cab heave, pitch and roll acceleration as raw RMS,
as RMS in the 0.5-15 Hz band of the road test, and ISO 2631 weighted (Wk
heave, We pitch and roll), each with its change against passive.  Side by
side, so that no ranking rests on content above the band.

usage: tools/paper_tables.py [--cablab PATH] [SCENARIO...] [-- RUN-OPTION...]
"""
import json
import subprocess
import sys

AXES = ("heave", "pitch", "roll")
# (JSON group, key per axis, column title): raw, band, weighted
VIEWS = (("rms", AXES, "raw"), ("rms_band", AXES, "0.5-15 Hz"),
         ("iso2631", ("heave_wk", "pitch_we", "roll_we"), "ISO 2631"))
PAPER = ("scenarios/paper_class_a.lua", "scenarios/paper_class_b.lua", "scenarios/paper_bump.lua")
ROUND_OFF = 1e-9  # no motion: no change against it (a bump on both tracks has no roll)


def run(cablab, scenario, extra):
    out = subprocess.run([cablab, "run", scenario, "--json"] + extra, check=True, capture_output=True, text=True)
    return json.loads(out.stdout)


def cell(value, passive):
    if passive is None or abs(passive) < ROUND_OFF:
        return "%.4f" % value
    return "%.4f (%+.0f %%)" % (value, 100 * (value - passive) / passive)


def table(doc):
    results = {r["controller"]: r for r in doc["results"]}
    passive = results.get("passive")
    axes = [a for a in range(3) if passive is None or passive["rms"][AXES[a]] >= ROUND_OFF]
    head = ["controller"] + ["%s %s" % (AXES[a], title) for a in axes for _, _, title in VIEWS]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for name, r in results.items():
        row = [name]
        for a in axes:
            for group, keys, _ in VIEWS:
                p = passive[group][keys[a]] if passive and name != "passive" else None
                row.append(cell(r[group][keys[a]], p))
        lines.append("| " + " | ".join(row) + " |")
    return "\n".join(lines)


def main(argv):
    cablab, scenarios, extra = "./build/src/app/cablab", [], []
    i = 0
    while i < len(argv):
        if argv[i] == "--cablab":
            cablab = argv[i + 1]
            i += 2
        elif argv[i] == "--":
            extra = argv[i + 1:]
            break
        elif argv[i] in ("-h", "--help"):
            print(__doc__.strip())
            return 0
        else:
            scenarios.append(argv[i])
            i += 1
    for s in scenarios or PAPER:
        doc = run(cablab, s, extra)
        road = doc["scenario"]
        print("%s (`%s`, %g s; m/s² for heave, rad/s² for pitch and roll):\n" % (road["name"], s, road["duration"]))
        print(table(doc) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
