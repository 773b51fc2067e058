"""test_merge_table.py -- the human table of `cablab merge`: the most
controllers a run takes (nine) at a point of two seeds, each line at most
100 columns, every figure row labelled with its unit, every controller and
pair shown, and intervals printed with the digits they need: one far below
the figures' own decimals prints as "±<1e-6", none at all (equal seeds) as
"±0", never as a row of zeros ("±0.0000").  The runs are made here; the
second seed's line is then edited so that one controller's figures lie a
hair apart across the seeds, and another's not at all."""
import json
import re
import subprocess
import sys
import tempfile

cablab = sys.argv[1]
failures = 0
MAX_COLUMNS = 100
# seven shipped controllers; two copies of skyhook under stems of their own make nine
SHIPPED = ["passive", "pid", "fuzzy_pid", "mpc", "plugins/skyhook.lua", "plugins/lqr.lua", "plugins/groundhook.lua"]
# a figure row's label ends with its unit, as metrics_fields gives them
UNIT = re.compile(r"^\S.{0,18}\s(m|rad)/s\^[0-9.]+\s\s")


def check(cond, what):
    global failures
    print(("  ok   " if cond else "  FAIL ") + what)
    failures += not cond


with tempfile.TemporaryDirectory() as tmp:
    with open("plugins/skyhook.lua") as f:
        skyhook = f.read()
    names = list(SHIPPED)
    for stem in ["hook_a", "hook_b"]:
        path = f"{tmp}/{stem}.lua"
        with open(path, "w") as f:
            f.write(skyhook)
        names.append(path)
    run = subprocess.run([cablab, "run", "scenarios/paper_class_a.lua", "--set", "duration=2",
                          "--set", "controllers=" + ",".join(names), "--seeds", "2", "--jsonl", "--trust"],
                         capture_output=True, text=True)
    check(run.returncode == 0, f"the sweep of {len(names)} controllers runs: {run.stderr.strip()[:300]}")
    lines = [json.loads(l) for l in run.stdout.splitlines() if l.strip()]
    check(len(lines) == 2, f"{len(lines)} lines, want 2")
    # pid: the second seed a hair from the first; mpc: equal to it
    first = {r["controller"]: r for r in lines[0]["run"]["results"]}
    for r in lines[1]["run"]["results"]:
        if r["controller"] in ("pid", "mpc"):
            src = first[r["controller"]]
            r["rms"] = {k: v + (1e-9 if r["controller"] == "pid" else 0) for k, v in src["rms"].items()}
    edited = f"{tmp}/edited.jsonl"
    with open(edited, "w") as f:
        for l in lines:
            f.write(json.dumps(l) + "\n")
    merge = subprocess.run([cablab, "merge", edited], capture_output=True, text=True)
    check(merge.returncode == 0, f"merge: exit {merge.returncode}: {merge.stderr.strip()[:300]}")
    text = merge.stdout.splitlines()
    # the command line the grid came from breaks only between its words (the
    # controllers' list is one); the table follows its first blank line
    table = text[text.index(""):] if "" in text else text
    head = text[:len(text) - len(table)]
    check(len(head) > 2 and all(len(l) <= MAX_COLUMNS or (l.startswith("  --set ") and l.count(" --set ") == 1)
                                for l in head),
          "the grid's command line is wrapped between its words")
    widest = max(len(l) for l in table)
    check(widest <= MAX_COLUMNS, f"the widest line has {widest} columns, at most {MAX_COLUMNS}")
    rows = [l for l in table if "±" in l]
    check(len(rows) > 0, f"{len(rows)} rows of figures")
    unitless = [l for l in rows if not UNIT.match(l)]
    check(not unitless, f"every figure row has its unit: {unitless[:2]}")
    heads = " ".join(l for l in table if l.startswith(" "))
    stems = ["passive", "pid", "fuzzy_pid", "mpc", "skyhook", "lqr", "groundhook", "hook_a", "hook_b"]
    missing = [s for s in stems if not re.search(r"(^|\s)" + s + r"(\s|$)", heads)]
    check(not missing, f"every controller heads a column: missing {missing}")
    check("pid - mpc" in heads and "hook_a - hook_b" in heads, "the pairs head columns")
    zeros = [l for l in rows if re.search(r"±0\.0+(?![0-9])", l)]
    check(not zeros, f"no interval printed as zeros: {zeros[:2]}")
    pid_row = [l for l in rows if l.startswith("heave rms") and "±<1e-6" in l]
    check(len(pid_row) >= 1, "a hair's interval (pid's heave) prints as ±<1e-6")
    zero_ci = [l for l in rows if l.startswith("heave rms") and re.search(r"±0(?![.0-9])", l)]
    check(len(zero_ci) >= 1, "equal seeds (mpc's heave) print as ±0")

print(f"test_merge_table: {'FAILED' if failures else 'passed'} ({failures} failed checks)")
sys.exit(1 if failures else 0)
