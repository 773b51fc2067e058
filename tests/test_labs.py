#!/usr/bin/env python3
"""test_labs.py -- the labs: scenarios, handouts and computed answer keys.

Every lab scenario runs headless; `cablab lab N` names a handout and a
scenario that exist; `cablab lab N --answers` runs every question, each of
whose numbers the handout asks, and draws the closing figure with --plot;
every question of a key has its expected answer and its why; a question
that changes another (its baseline) prints other figures than it, and no
two questions print the same figures (a question that changes nothing);
the key is computed, so a changed parameter changes it; the tune keys
read the document of `tune --json`, the psd keys its octaves; and the
copies
that labs 3 and 4 ask the student to make run from another directory.
Usage: test_labs.py CABLAB (run from the source root).
"""
import glob
import json
import math
import os
import re
import shlex
import shutil
import subprocess
import sys
import tempfile

CABLAB = os.path.abspath(sys.argv[1])
failed = 0


def check(ok, what):
    global failed
    print(("ok   " if ok else "FAIL ") + what)
    failed += not ok


def cablab(*args, cwd=None):
    return subprocess.run([CABLAB] + list(args), capture_output=True, text=True, cwd=cwd)


# What a question's output is judged by: its numbers to 4 digits, without
# the lines that say what ran (the command, its overrides, the road, the
# title) or how long it took.
SAYS_WHAT_RAN = re.compile(r"^(\$ |overrides:|road:|--|cablab |# )|step time")
NUMBER = re.compile(r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?")


KEY_LINE = re.compile(r"^(baseline|expected|why):", re.M)


def split_key(section):
    """A question's section: what its command printed, and its key (from the first key line on)."""
    m = KEY_LINE.search(section)
    return (section[:m.start()], section[m.start():]) if m else (section, "")


def figures(section):
    lines = split_key(section)[0].splitlines()[1:]   # the question's own line
    out = []
    for k, line in enumerate(lines):
        if SAYS_WHAT_RAN.search(line) or (k and lines[k - 1].startswith("$ cablab run")):
            continue
        out += ["%.4g" % float(x) for x in NUMBER.findall(line)]
    return out


def sections(key):
    """(heading, section) of every question of a key but the figure."""
    out = []
    for section in re.split(r"^== ", key, flags=re.M)[1:]:
        heading = section.split("\n", 1)[0]
        if not heading.startswith("figure"):
            out.append((heading, section))
    return out


def key_faults(key):
    """The questions without an expected answer or a why, and those whose run prints the figures of its baseline."""
    faults = []
    heads = sections(key)
    for heading, section in heads:
        part = split_key(section)[1]
        if not re.search(r"^expected: \S", part, re.M) or not re.search(r"^why: +\S", part, re.M):
            faults.append("%s: no expected/why" % heading)
        m = re.search(r"^baseline: (.+)$", part, re.M)
        if m:
            base = [sec for h, sec in heads if h.startswith(m.group(1))]
            if not base:
                faults.append("%s: its baseline %s is not in the key" % (heading, m.group(1)))
            elif figures(base[0]) == figures(section):
                faults.append("%s: the same figures as its baseline %s" % (heading, m.group(1)))
    return faults


def same_figures(key):
    """The pairs of questions of a key (figure excluded) that print the same figures."""
    seen, same = {}, []
    for section in re.split(r"^== ", key, flags=re.M)[1:]:
        question = section.split("\n", 1)[0]
        if question.startswith("figure"):
            continue
        f = tuple(figures(section))
        if f and f in seen:
            same.append((question, seen[f]))
        seen.setdefault(f, question)
    return same


scenarios = sorted(glob.glob("scenarios/labs/lab*.lua"))
check(len(scenarios) >= 6, "%d lab scenarios (at least six)" % len(scenarios))
for s in scenarios:
    r = cablab("run", s, "--set", "duration=3")
    check(r.returncode == 0 and "heave rms" in r.stdout, "cablab run %s: exit %d" % (s, r.returncode))

keys = {}
with tempfile.TemporaryDirectory() as tmp:
    n = 1
    while True:
        start = cablab("lab", str(n))
        if start.returncode:
            break
        handout = re.search(r"handout:\s+(\S+)", start.stdout).group(1)
        scenario = re.search(r"scenario:\s+(\S+)", start.stdout).group(1)
        check(os.path.isfile(handout) and os.path.isfile(scenario), "lab %d: %s and %s exist" % (n, handout, scenario))
        fig = os.path.join(tmp, "lab%d.png" % n)
        key = cablab("lab", str(n), "--answers", "--plot", fig, cwd=tmp)
        keys[n] = key.stdout
        check(key.returncode == 0, "lab %d --answers exits 0 %s" % (n, key.stderr[-300:]))
        check(os.path.getsize(fig) > 10000 if os.path.exists(fig) else False, "lab %d: its figure is drawn" % n)
        text = open(handout).read()
        qs = re.findall(r"^== (\d+\.\d+) ", key.stdout, re.M)
        check(len(qs) >= 3, "lab %d: %d questions answered" % (n, len(qs)))
        missing = [q for q in qs if "**%s**" % q not in text]
        check(not missing, "lab %d: the handout asks every question the key answers (missing %s)" % (n, missing))
        unanswered = [q for q in re.findall(r"^\*\*(\d+\.\d+)\*\*", text, re.M) if q not in qs]
        check(not unanswered, "lab %d: the key answers every question of the handout (not %s)" % (n, unanswered))
        check("--plot" in text.split("**Figure.**")[-1], "lab %d: the handout ends with its --plot figure" % n)
        faults = key_faults(key.stdout)
        check(not faults, "lab %d: every question has its expected answer and why, and differs from its baseline %s"
              % (n, faults))
        # a key that cannot read its run's document prints nan for the figure
        unread = [l for l in key.stdout.splitlines() if re.search(r"\bnan\b", l, re.I)]
        check(not unread, "lab %d: every figure of the key was read from its run %s" % (n, unread[:2]))
        nbase = len(re.findall(r"^baseline: ", key.stdout, re.M))
        check(nbase >= 1, "lab %d: %d questions compared with a baseline" % (n, nbase))
        same = same_figures(key.stdout)
        check(not same, "lab %d: every question's run differs from the questions before it (the same figures: %s)"
              % (n, same))
        n += 1
    check(n - 1 >= 6, "%d labs (at least six)" % (n - 1))
    check(start.returncode == 2, "lab %d does not exist: exit 2" % n)

    # the key is computed: a parameter changed, the figures change
    plain = cablab("lab", "1", "--answers").stdout
    heavy = cablab("lab", "1", "--answers", "--set", "vehicle.cab_mass=1300").stdout

    def heave_mode(text):
        return float(re.search(r"^\s*\d+\s+([\d.]+)\s+[\d.]+\s+cab heave$", text, re.M).group(1))

    check(heave_mode(heavy) < heave_mode(plain), "lab 1 key: a heavier cab lowers the heave mode (%.3f -> %.3f Hz)"
          % (heave_mode(plain), heave_mode(heavy)))
    # the headings and the run tables list the overrides they ran with: not a question of their own
    def questions(text):
        return [re.sub(r" \(.*\)$", "", l) for l in text.splitlines() if l.startswith("== ")]

    check(len(questions(plain)) == len(questions(heavy)) and plain != heavy, "lab 1 key: same questions, other figures")
    for mass in ("1100", "1200"):
        light = cablab("lab", "1", "--answers", "--set", "vehicle.cab_mass=" + mass).stdout
        check(not same_figures(light) and not key_faults(light),
              "lab 1 key with a teacher's cab of %s kg: 1.2's cab is heavier still (%s %s)"
              % (mass, same_figures(light), key_faults(light)))
        check("(vehicle.cab_mass=%s, vehicle.cab_mass=%g)" % (mass, 1.2 * float(mass)) in light,
              "lab 1 key: 1.2's heading says what ran, the teacher's cab and its own")
    # the road keys read `road --json`: its bands are the table --psd prints
    args = ["road", "--class", "B", "--speed", "10", "--duration", "300", "--seed", "1"]
    table = cablab(*args, "--psd").stdout
    try:
        doc = json.loads(cablab(*args, "--json").stdout)
    except ValueError:
        doc = {"bands": [], "fit": {}}
    rows = [[float(x) for x in l.split()] for l in table.splitlines() if re.match(r"^\s+[\d.]+\s+[\d.e+-]+\s", l)]
    same = len(rows) == len(doc["bands"]) > 3 and all(
        abs(r[0] - b["n"]) < 1e-4 and abs(r[1] / b["estimate"] - 1) < 1e-3 and abs(r[3] - b["ratio"]) < 0.006
        for r, b in zip(rows, doc["bands"]))
    slope = doc["fit"].get("slope") if doc["fit"] else None
    check(same and slope is not None and ("slope %.3f" % slope) in table,
          "road --json: the bands and fit that --psd prints (%d rows, slope %s)" % (len(rows), slope))
    road_key = cablab("lab", "2", "--answers").stdout
    check(slope is not None and ("slope %.3f against -2" % slope) in road_key,
          "lab 2.1's key cites the slope of road --json (%s)" % slope)
    # the whys that a model derives: figures the test derives again from
    # the modes and from the key's own numbers
    def why(lab, question):
        sec = [sec for h, sec in sections(keys.get(lab, "")) if h.startswith(question)]
        m = re.search(r"^why: +(.*?)(?=^\S|\Z)", sec[0], re.M | re.S) if sec else None
        return " ".join(m.group(1).split()) if m else ""

    # the psd keys read `psd --json`: its octaves are the table psd prints,
    # and their squares add up to the spectrum's integral over the bands
    args = ["psd", "scenarios/labs/lab5_fuzzy.lua"]
    table = cablab(*args).stdout
    try:
        doc = json.loads(cablab(*args, "--json").stdout)
    except ValueError:
        doc = {"results": [], "freq_hz": [0, 1]}
    text, bad = {}, []
    for block in table.split("\n\n"):
        head = re.match(r"^(\w+) acceleration RMS .*\n +band \[Hz\] +(.*)\n", block)
        if head:
            names = head.group(2).split()
            rows = re.findall(r"^ +([\d.]+)-([\d.]+) +(.*)$", block, re.M)
            for c, name in enumerate(names):
                text[(name, head.group(1))] = [(lo, hi, row.split()[c]) for lo, hi, row in rows]
    f = doc["freq_hz"]
    df = f[1] - f[0]
    for r in doc["results"]:
        for axis in ("heave", "pitch", "roll"):
            oct_, rows = r["octaves"][axis], text.get((r["controller"], axis), [])
            if len(oct_) != len(rows) or len(rows) < 5:
                bad.append("%s %s: %d octaves, %d rows" % (r["controller"], axis, len(oct_), len(rows)))
                continue
            for o, (lo, hi, rms) in zip(oct_, rows):
                if ("%.2f" % o["lo_hz"], "%.2f" % o["hi_hz"], "%.4g" % o["rms"]) != (lo, hi, rms):
                    bad.append("%s %s: %s against the row %s-%s %s" % (r["controller"], axis, o, lo, hi, rms))
            squares = sum(o["rms"] ** 2 for o in oct_)
            rows_sq = sum(float(rms) ** 2 for _, _, rms in rows)
            inside = sum(p * df for fk, p in zip(f, r[axis]) if oct_[0]["lo_hz"] <= fk < oct_[-1]["hi_hz"])
            if abs(rows_sq / squares - 1) > 1e-3 or abs(inside / squares - 1) > 1e-9:
                bad.append("%s %s: sum of squares %.6g, of the rows %.6g, the spectrum over the bands %.6g"
                           % (r["controller"], axis, squares, rows_sq, inside))
    check(len(doc["results"]) == 3 and not bad,
          "psd --json: its octaves are the printed table, and add in squares to the spectrum's integral %s" % bad[:3])
    # 5.4's key: the octave of the largest difference and its share of the
    # PID's heave variance, from that document
    lanes = {r["controller"]: r["octaves"]["heave"] for r in doc["results"]}
    w = why(5, "5.4")
    if "pid" in lanes and "fuzzy_pid" in lanes:
        d = [abs(z["rms"] / p["rms"] - 1) for p, z in zip(lanes["pid"], lanes["fuzzy_pid"])]
        at = d.index(max(d))
        var = sum(p["rms"] ** 2 for p in lanes["pid"])
        want = "the %.2f-%.2f Hz octave holds %.1f%% of the PID's heave variance" % (
            lanes["pid"][at]["lo_hz"], lanes["pid"][at]["hi_hz"], 100 * lanes["pid"][at]["rms"] ** 2 / var)
    else:
        want = "?"
    check(w.startswith("measured") and want in w, "5.4's why: measured, the octave of psd --json's largest difference "
          "and its share (%s; %s)" % (want, w))
    modes = json.loads(cablab("modes", "--json").stdout)["modes"]
    f_heave = [m["freq_hz"] for m in modes if m["dominant"] == "cab heave"][0]
    w = why(6, "6.4")
    check("is %.2f of its acceleration weight" % (50 / (2 * math.pi * f_heave) ** 2) in w,
          "6.4's why: q_vel 50 against q_acc 1 at the cab heave mode, %.2f (%s)" % (50 / (2 * math.pi * f_heave) ** 2, w))
    w = why(6, "6.3")
    check("(2 f H) %.0f%% of the time at the cab heave mode" % (100 * 2 * f_heave * 0.1) in w,
          "6.3's why: a plan of 20 x 5 ms spans a reversal at the heave mode (%s)" % w)
    w = why(6, "6.8")
    check("in %.1f%% of the steps at the cab heave mode" % (100 * 2 * f_heave * 0.005) in w,
          "6.8's why: a 5 ms step holds a reversal at the heave mode (%s)" % w)
    w = why(6, "6.7")
    check(w.startswith("measured, not derived"), "6.7's why says it is measured (%s)" % w)
    w = why(3, "3.2")
    m = re.search(r"at c_sky (\d+) a request passes the hard end once the cab moves (\d+\.\d+) times .* at (\d+) "
                  r"already at (\d+\.\d+)", w)
    check(m is not None and abs(float(m.group(2)) / float(m.group(4)) - float(m.group(3)) / float(m.group(1))) < 0.1,
          "3.2's why: the cab-to-mount velocity past the hard end falls as 1/c_sky (%s)" % w)
    w, e = why(4, "4.3 by the optimiser"), [sec for h, sec in sections(keys.get(4, "")) if h.startswith("4.3 by")]
    m = re.search(r"damping ratio kp / 2 sqrt\(k m\) of (\d+\.\d+) -> (\d+\.\d+)", w)
    x = re.search(r"heave kp x(\d+(?:\.\d+)?)", e[0]) if e else None
    check(m is not None and x is not None and abs(float(m.group(2)) / float(m.group(1)) - float(x.group(1))) < 0.1,
          "4.3's why: the damping ratio moves as the tuned heave kp (%s)" % w)
    # the tune keys read `tune --json`: the same command's document gives
    # the key's J and ratios, the gains 4.4 runs with (the Lua table's 5
    # digits) and lab 7's gain
    def tune_doc(lab, question):
        sec = [sec for h, sec in sections(keys.get(lab, "")) if h.startswith(question)]
        cmd = re.search(r"^\$ cablab (tune .*)$", sec[0], re.M) if sec else None
        r = cablab(*shlex.split(cmd.group(1)), "--json") if cmd else None
        try:
            return json.loads(r.stdout), split_key(sec[0])[1]
        except (AttributeError, ValueError):
            return None, ""

    doc, key = tune_doc(4, "4.3 by the optimiser")
    if doc:
        rms = doc["figures"]["rms"]
        want = "J %.4f at the start (the built-in gains) -> %.4f tuned; per axis rms/passive heave %.3f, pitch %.3f, " \
               "roll %.3f." % (doc["j_start"], doc["j_tuned"], rms["heave"]["ratio"], rms["pitch"]["ratio"],
                              rms["roll"]["ratio"])
        sets = ["--set %s=%s" % (p["path"], ",".join("%.5g" % v for v in p["tuned"])) for p in doc["params"]]
        run44 = [sec for h, sec in sections(keys.get(4, "")) if h.startswith("4.4 the gains of 4.3")]
    check(doc is not None and want in " ".join(key.split()) and doc["j_tuned"] <= doc["j_start"],
          "lab 4.3's key: J and the ratios of tune --json (%s)" % (want if doc else "no document"))
    check(doc is not None and run44 and all(s in run44[0] for s in sets),
          "lab 4.4 runs with the gains of 4.3's tune --json (%s)" % (sets if doc else "no document"))
    doc, key = tune_doc(7, "7.3")
    gain = [p for p in doc["params"] if p["path"] == "mine.gain"] if doc else []
    want = "gain %.0f (from %.0f): J %.4f -> %.4f" % (gain[0]["tuned"], gain[0]["start"], doc["j_start"],
                                                     doc["j_tuned"]) if gain else "?"
    check(want in " ".join(key.split()), "lab 7.3's key: the gain and J of tune --json (%s)" % want)
    doc, key = tune_doc(6, "6.6")
    f = doc["figures"]["rms"] if doc else {}
    want = "heave %.4f against skyhook's %.4f" % (f["heave"]["tuned"], f["heave"]["references"][0]) if f else "?"
    check(f and f["heave"]["in_j"] and not f["roll"]["in_j"] and want in " ".join(key.split()),
          "lab 6.6's key: heave against the skyhook's of tune --json (%s)" % want)
    clip = cablab("lab", "3", "--answers").stdout
    check(re.search(r"^value .* clipped$", clip, re.M) is not None, "lab 3.2's sweep prints the clipped fraction")
    # lab 5.3's tally of the heave inputs over the seven terms: every row is
    # a whole run, and doubled input ranges put ec on its end terms less often
    fuzzy = cablab("lab", "5", "--answers").stdout
    rows = [[float(x) for x in re.findall(r"([\d.]+)%", l)] for l in fuzzy.splitlines() if l.startswith("ec = ")]
    sums = [sum(r) for r in rows]
    check(len(rows) == 2 and all(abs(t - 100) < 0.5 for t in sums), "lab 5.3: ec's shares sum to 100 %% in each run %s"
          % sums)
    check(len(rows) == 2 and rows[1][0] + rows[1][6] < rows[0][0] + rows[0][6],
          "lab 5.3: doubled ranges, ec on NB or PB less often (%s)" % [r[0] + r[6] for r in rows])
    shutil.copy("scenarios/labs/lab4_pid.lua", os.path.join(tmp, "mine4.lua"))
    r = cablab("run", "mine4.lua", "--set", "duration=3", "--set", "road.class=B", "--set", "road.speed=5", cwd=tmp)
    check(r.returncode == 0, "lab 4.4: a copy of the scenario runs from another directory %s" % r.stderr[-200:])
    text = open("scenarios/labs/lab3_skyhook.lua").read().replace("soft = 0.2, hard = 3.0", "soft = 0.05, hard = 5")
    open(os.path.join(tmp, "mine3.lua"), "w").write(text)
    r = cablab("run", "mine3.lua", "--set", "duration=3", cwd=tmp)
    check(r.returncode == 0 and "skyhook" in r.stdout, "lab 3.4: the copied scenario with a wider band runs %s"
          % r.stderr[-200:])

print("test_labs: %s (%d failed checks)" % ("passed" if not failed else "FAILED", failed))
sys.exit(1 if failed else 0)
