#!/usr/bin/env bash
# test_tune.sh -- `cablab tune` compares with the best of its references:
# the reference figure it reports for each axis is the lowest RMS of the
# references on that axis (as `cablab run --json` measures them on the
# same road), and names the reference it came from; --iso adds the ISO 2631
# weighted axes against passive; --seeds judges on several roads; --axes
# keeps J to the axes named; --json's document holds what the text says
# (the tuned values of the Lua table, J, the figures of stderr) and what
# the runs measure (the start values, passive's figures); a malformed
# --reference, --seeds or --axes is refused.
#
# usage: test_tune.sh CABLAB   (run from the source root, where scenarios/ is)
set -u
. "$(dirname "$0")/shlib.sh" "$@"

# verdict WHAT ARGS...: the Python check on stdin prints what is wrong with
# ARGS, one line each; nothing printed is a pass.  A failure quotes tune's
# stderr.
verdict() {
    local what=$1 out
    shift
    out=$(python3 - "$@" 2>&1)
    if [ -z "$out" ]; then
        echo "ok  $what"
    else
        echo "$out" | sed 's/^/    /'
        fail "$what (stderr: $(tr '\n' '|' <"$tmp/tune.err"))"
    fi
}

# check SCENARIO REFS ISO DURATION: tune pid against REFS (with --iso when
# ISO is 1) and compare its report with run --json of the same controllers.
check() {
    local scenario=$1 refs=$2 iso=$3 dur=$4 seeds=${5:-1} flag=() runs=()
    [ "$iso" = 1 ] && flag=(--iso)
    [ "$seeds" -gt 1 ] && flag+=(--seeds "$seeds")
    if ! "$cablab" tune "$scenario" --controller pid --reference "$refs" "${flag[@]}" --evaluations 3 \
        --set duration="$dur" -j 2 >"$tmp/gains.lua" 2>"$tmp/tune.err"; then
        fail "tune $scenario --reference $refs ${flag[*]}: $(cat "$tmp/tune.err")"
        return
    fi
    local want=$refs
    # the ISO figures compare with passive, whether or not it is a reference
    [ "$iso" = 1 ] && [[ ",$refs," != *,passive,* ]] && want="$refs,passive"
    for k in $(seq "$seeds"); do
        if ! "$cablab" run "$scenario" --json --set duration="$dur" --set controllers="$want" \
             --set road.seed="$k" >"$tmp/run$k.json"; then
            fail "run $scenario --set controllers=$want --set road.seed=$k"
            return
        fi
        runs+=("$tmp/run$k.json")
    done
    verdict "tune $scenario --reference $refs ${flag[*]}" "$refs" "$want" "$iso" "$tmp/tune.err" "$tmp/gains.lua" \
        "${runs[@]}" <<'EOF'
import json, math, re, sys
refs, ran, iso = sys.argv[1].split(","), sys.argv[2].split(","), sys.argv[3] == "1"
err, gains, runs = sys.argv[4], sys.argv[5], sys.argv[6:]
# over several roads a figure is the RMS over all of them: the root of the
# mean of the squared RMS of each, controller by controller
docs = [json.load(open(r))["results"] for r in runs]   # in the order of the controllers list
results = [{group: {key: math.sqrt(sum(d[c][group][key] ** 2 for d in docs) / len(docs))
                    for key in docs[0][c][group]}
            for group in ("rms", "iso2631")} for c in range(len(ran))]
text = open(err).read()
bad = []
report = {m.group(1): (m.group(2), m.group(3))
          for m in re.finditer(r"^cablab tune: (heave Wk|pitch We|roll We|heave|pitch|roll) +pid [0-9.]+ +"
                               r"best reference ([0-9.]+) \((\S+)\)", text, re.M)}
want = {}
for axis in ("heave", "pitch", "roll"):
    k = min(range(len(refs)), key=lambda k: results[k]["rms"][axis])
    want[axis] = ("%.4f" % results[k]["rms"][axis], refs[k])
if iso:
    passive = results[ran.index("passive")]["iso2631"]
    for axis, key in (("heave Wk", "heave_wk"), ("pitch We", "pitch_we"), ("roll We", "roll_we")):
        want[axis] = ("%.4f" % passive[key], "passive")
for axis, (value, name) in want.items():
    got = report.get(axis)
    # the bump has no roll: any reference is the lowest of zeros
    if got is None or got[0] != value or (got[1] != name and float(value) > 0):
        bad.append("%s: reported %s, want %s (%s)" % (axis, got, value, name))
if len(report) != len(want):
    bad.append("%d figures reported, want %d: %s" % (len(report), len(want), sorted(report)))
names = ", ".join("rms_" + r for r in refs)
rms = ("rms / min(%s) per axis" % names) if len(refs) > 1 else "rms / " + names
iso_text = "and ISO 2631 weighted / passive"
line = "cablab tune: J = the mean over heave, pitch and roll of " + rms + (" " + iso_text if iso else "") + "\n"
if line not in text:
    bad.append("no line " + line.strip())
header = "-- " + rms + " of the cab acceleration" + (",\n-- " + iso_text if iso else "") + ": "
gains_text = open(gains).read()
if header not in gains_text:
    bad.append("the gains file's header lacks " + repr(header))
if len(runs) > 1 and "each on %d roads" % len(runs) not in gains_text:
    bad.append("the gains file's header does not say %d roads" % len(runs))
print("\n".join(bad))
EOF
}

check scenarios/paper_class_a.lua passive,plugins/skyhook.lua 0 2
check scenarios/paper_class_a.lua passive,plugins/skyhook.lua 1 2
check scenarios/paper_class_a.lua plugins/skyhook.lua 0 2
# --seeds 2: every figure is the RMS over seeds 1 and 2
check scenarios/paper_class_a.lua passive,plugins/skyhook.lua 1 2 2
# on the bump LQR has the lower heave and skyhook the lower pitch: the
# best reference differs from axis to axis
check scenarios/paper_bump.lua plugins/skyhook.lua,plugins/lqr.lua 1 3

for bad in 0 1.5 101; do
    expect 2 "--seeds" -- tune scenarios/paper_class_a.lua --controller pid --seeds $bad
done

# --axes roll with --iso and the mean: J is the mean of the roll and roll We
# ratios the report prints, and heave and pitch say they are left out
if "$cablab" tune scenarios/paper_class_a.lua --controller pid --axes roll --iso --evaluations 3 \
       --set duration=2 -j 2 >"$tmp/gains.lua" 2>"$tmp/tune.err"; then
    verdict "tune --axes roll: J is the roll figures' alone" "$tmp/tune.err" "$tmp/gains.lua" <<'EOF'
import re, sys
text, gains = open(sys.argv[1]).read(), open(sys.argv[2]).read()
ratios = {m.group(1): m.group(2) for m in re.finditer(r"^cablab tune: (\w+(?: W[ek])?) +pid .*  (x[0-9.]+|not in J: [^\n]+)$", text, re.M)}
j = re.search(r"the mean over roll of\n.*?: [0-9.]+ at the start, ([0-9.]+) tuned", gains, re.S)
bad = []
if set(ratios) != {"heave", "pitch", "roll", "heave Wk", "pitch We", "roll We"}:
    bad.append("report lines: %s" % sorted(ratios))
elif not j:
    bad.append("the gains file does not say J is the mean over roll")
else:
    mean = (float(ratios["roll"][1:]) + float(ratios["roll We"][1:])) / 2
    if abs(float(j.group(1)) - mean) > 1e-3:
        bad.append("J %s, want the mean of the roll ratios %.4f" % (j.group(1), mean))
    for axis in ("heave", "pitch", "heave Wk", "pitch We"):
        if ratios[axis] != "not in J: --axes":
            bad.append("%s: %s" % (axis, ratios[axis]))
print("\n".join(bad))
EOF
else
    fail "tune --axes roll did not run: $(cat "$tmp/tune.err")"
fi
# --json: the same search as the text, in numbers.  Against the Lua table
# (5 digits), its header's J (4), stderr's figures and ratios (4 and 3),
# and run --json's settings and passive figures on the same road.
args=(scenarios/paper_class_a.lua --controller pid --reference passive,plugins/skyhook.lua --iso --evaluations 6
      --set duration=2 -j 2)
if "$cablab" tune "${args[@]}" >"$tmp/gains.lua" 2>"$tmp/tune.err" &&
   "$cablab" tune "${args[@]}" --json --out "$tmp/out.lua" >"$tmp/tune.json" 2>"$tmp/json.err" &&
   "$cablab" run scenarios/paper_class_a.lua --json --set duration=2 --set controllers=passive >"$tmp/run.json"; then
    verdict "tune --json: the text's values, J tuned <= J start" "$tmp/tune.json" "$tmp/gains.lua" "$tmp/tune.err" \
        "$tmp/run.json" "$tmp/out.lua" <<'EOF'
import json, re, sys
doc, lua, err = json.load(open(sys.argv[1])), open(sys.argv[2]).read(), open(sys.argv[3]).read()
run, out = json.load(open(sys.argv[4])), open(sys.argv[5]).read()
bad = []
def near(a, b, digits):
    """a printed as b: to `digits` significant digits, or (digits <= 0) to 10^digits."""
    return abs(a - b) <= 0.6 * 10 ** -digits * abs(b) if digits > 0 else abs(a - b) <= 0.6 * 10 ** digits
table = {m.group(1): [float(x) for x in m.group(2).strip("{} ").split(",")]
         for m in re.finditer(r"^  (\w+) = (\{[^}]*\}|[^,\n]+),$", lua, re.M)}
params = {p["path"]: p for p in doc["params"]}
if sorted("pid." + k for k in table) != sorted(params):
    bad.append("fields: Lua %s, JSON %s" % (sorted(table), sorted(params)))
for key, values in table.items():
    p = params.get("pid." + key, {})
    tuned, start = p.get("tuned", []), p.get("start", [])
    if len(tuned) != len(values) or not all(near(a, b, 5) for a, b in zip(tuned, values)):
        bad.append("pid.%s tuned %s, the Lua table %s" % (key, tuned, values))
    if start != run["scenario"]["settings"]["pid"][key]:
        bad.append("pid.%s start %s, the scenario's %s" % (key, start, run["scenario"]["settings"]["pid"][key]))
m = re.search(r": ([0-9.]+) at the start, ([0-9.]+) tuned", lua)
if not m or not near(doc["j_start"], float(m.group(1)), -4) or not near(doc["j_tuned"], float(m.group(2)), -4):
    bad.append("J %s -> %s, the header says %s" % (doc["j_start"], doc["j_tuned"], m and m.groups()))
if not doc["j_tuned"] <= doc["j_start"]:
    bad.append("J tuned %s above J at the start %s" % (doc["j_tuned"], doc["j_start"]))
names = {"heave": ("rms", "heave"), "pitch": ("rms", "pitch"), "roll": ("rms", "roll"),
         "heave Wk": ("iso2631", "heave_wk"), "pitch We": ("iso2631", "pitch_we"), "roll We": ("iso2631", "roll_we")}
lines = list(re.finditer(r"^cablab tune: (\w+(?: W[ek])?) +pid ([0-9.]+) +best reference ([0-9.]+) \((\S+)\)  x([0-9.]+)$",
                         err, re.M))
if len(lines) != 6:
    bad.append("%d figure lines on stderr, want 6" % len(lines))
refs = doc["objective"]["references"]
for l in lines:
    g, k = names[l.group(1)]
    f = doc["figures"][g][k]
    base = f["references"][refs.index(f["best_reference"])] if g == "rms" else f["passive"]
    if not (near(f["tuned"], float(l.group(2)), -4) and near(base, float(l.group(3)), -4)
            and f["best_reference"] == l.group(4) and near(f["ratio"], float(l.group(5)), -3) and f["in_j"]):
        bad.append("%s: %s, stderr %s" % (l.group(1), f, l.group(0)))
    if g == "rms" and base != min(f["references"]):
        bad.append("%s: the best reference %s is not the lowest of %s" % (l.group(1), base, f["references"]))
    passive = run["results"][0][g][k]
    if not near(f["passive"], passive, 9) or f["passive"] != f["references"][refs.index("passive")]:
        bad.append("%s: passive %s, run --json %s, references %s" % (l.group(1), f["passive"], passive, f["references"]))
strip = lambda t: [l for l in t.splitlines() if not l.startswith("--   cablab")]
if strip(out) != strip(lua):
    bad.append("--json --out wrote another Lua table than the text run printed")
print("\n".join(bad))
EOF
else
    fail "tune --json did not run: $(cat "$tmp/tune.err" "$tmp/json.err" 2>/dev/null)"
fi

for bad in yaw "" heave,,roll; do
    expect 2 "--axes" -- tune scenarios/paper_class_a.lua --controller pid --axes "$bad"
done

# refused WANT REFS: --reference REFS is refused with status 2, one line on
# stderr containing WANT, nothing on stdout.
refused() {
    expect 2 "$1" -- tune scenarios/paper_class_a.lua --controller pid --reference "$2" --evaluations 3 --set duration=2
}
refused "--reference" "passive,,x"
refused "--reference" ",passive"
refused "--reference" "passive,"
refused "at most 4" "passive,pid,mpc,fuzzy_pid,plugins/skyhook.lua"

finish
