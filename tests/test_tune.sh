#!/usr/bin/env bash
# test_tune.sh -- `cablab tune` compares with the best of its references:
# the reference figure it reports for each axis is the lowest RMS of the
# references on that axis (as `cablab run --json` measures them on the
# same road), and names the reference it came from; --iso adds the ISO 2631
# weighted axes against passive; --seeds judges on several roads; a
# malformed --reference or --seeds is refused.
#
# usage: test_tune.sh CABLAB   (run from the source root, where scenarios/ is)
set -u
. "$(dirname "$0")/shlib.sh" "$@"

# check SCENARIO REFS ISO DURATION: tune pid against REFS (with --iso when
# ISO is 1) and compare its report with run --json of the same controllers.
check() {
    local scenario=$1 refs=$2 iso=$3 dur=$4 flag=()
    [ "$iso" = 1 ] && flag=(--iso)
    if ! "$cablab" tune "$scenario" --controller pid --reference "$refs" "${flag[@]}" --evaluations 3 \
        --set duration="$dur" -j 2 >"$tmp/gains.lua" 2>"$tmp/tune.err"; then
        fail "tune $scenario --reference $refs ${flag[*]}: $(cat "$tmp/tune.err")"
        return
    fi
    local want=$refs
    # the ISO figures compare with passive, whether or not it is a reference
    [ "$iso" = 1 ] && [[ ",$refs," != *,passive,* ]] && want="$refs,passive"
    if ! "$cablab" run "$scenario" --json --set duration="$dur" --set controllers="$want" >"$tmp/run.json"; then
        fail "run $scenario --set controllers=$want"
        return
    fi
    if python3 - "$refs" "$want" "$iso" "$tmp/run.json" "$tmp/tune.err" "$tmp/gains.lua" <<'EOF'; then
import json, re, sys
refs, ran, iso = sys.argv[1].split(","), sys.argv[2].split(","), sys.argv[3] == "1"
run, err, gains = sys.argv[4:7]
results = json.load(open(run))["results"]          # in the order of the controllers list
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
line = "cablab tune: J = the mean over the axes of " + rms + (" " + iso_text if iso else "") + "\n"
if line not in text:
    bad.append("no line " + line.strip())
header = "-- " + rms + " of the cab acceleration" + (",\n-- " + iso_text if iso else "") + ": "
if header not in open(gains).read():
    bad.append("the gains file's header lacks " + repr(header))
for b in bad:
    print("   ", b)
sys.exit(1 if bad else 0)
EOF
        echo "ok  tune $scenario --reference $refs ${flag[*]}"
    else
        fail "tune $scenario --reference $refs ${flag[*]} (stderr: $(tr '\n' '|' <"$tmp/tune.err"))"
    fi
}

check scenarios/paper_class_a.lua passive,plugins/skyhook.lua 0 2
check scenarios/paper_class_a.lua passive,plugins/skyhook.lua 1 2
check scenarios/paper_class_a.lua plugins/skyhook.lua 0 2
# on the bump LQR has the lower heave and skyhook the lower pitch: the
# best reference differs from axis to axis
check scenarios/paper_bump.lua plugins/skyhook.lua,plugins/lqr.lua 1 3

# --seeds 2: the reference figure is the RMS over both roads, the root of
# the mean of the two squared RMS that run --json measures on seeds 1 and 2
if "$cablab" tune scenarios/paper_class_a.lua --controller pid --reference passive --seeds 2 --evaluations 2 \
       --set duration=2 -j 2 >"$tmp/gains.lua" 2>"$tmp/tune.err" &&
   "$cablab" run scenarios/paper_class_a.lua --json --set duration=2 --set controllers=passive \
       --set road.seed=1 >"$tmp/s1.json" &&
   "$cablab" run scenarios/paper_class_a.lua --json --set duration=2 --set controllers=passive \
       --set road.seed=2 >"$tmp/s2.json"; then
    if python3 - "$tmp/s1.json" "$tmp/s2.json" "$tmp/tune.err" "$tmp/gains.lua" <<'EOF'; then
import json, math, re, sys
a, b = (json.load(open(f))["results"][0]["rms"] for f in sys.argv[1:3])
text, gains = open(sys.argv[3]).read(), open(sys.argv[4]).read()
bad = []
for axis in ("heave", "pitch", "roll"):
    want = "%.4f" % math.sqrt((a[axis] ** 2 + b[axis] ** 2) / 2)
    m = re.search(r"^cablab tune: %s +pid [0-9.]+ +best reference ([0-9.]+)" % axis, text, re.M)
    if not m or m.group(1) != want:
        bad.append("%s: reported %s, want %s" % (axis, m and m.group(1), want))
if "each on 2 roads of 2 s" not in gains:
    bad.append("the gains file's header does not say 2 roads")
for x in bad:
    print("   ", x)
sys.exit(1 if bad else 0)
EOF
        echo "ok  tune --seeds 2: the reference is the RMS over both roads"
    else
        fail "tune --seeds 2 (stderr: $(tr '\n' '|' <"$tmp/tune.err"))"
    fi
else
    fail "tune --seeds 2 did not run: $(cat "$tmp/tune.err")"
fi
for bad in 0 1.5 101; do
    if "$cablab" tune scenarios/paper_class_a.lua --controller pid --seeds $bad >/dev/null 2>"$tmp/err"; then
        fail "--seeds $bad was taken"
    elif ! grep -q -- "--seeds" "$tmp/err"; then
        fail "--seeds $bad refused without naming it: $(cat "$tmp/err")"
    fi
done

# expect WANT REFS: --reference REFS is refused with status 2, one line on
# stderr containing WANT, nothing on stdout.
expect() {
    "$cablab" tune scenarios/paper_class_a.lua --controller pid --reference "$2" --evaluations 3 \
        --set duration=2 >"$tmp/out" 2>"$tmp/err" </dev/null
    local rc=$?
    if [ "$rc" -ne 2 ] || [ -s "$tmp/out" ] || [ "$(wc -l <"$tmp/err")" -ne 1 ] || ! grep -qF -- "$1" "$tmp/err"; then
        fail "tune --reference \"$2\": exit $rc, stderr: $(cat "$tmp/err")"
    else
        echo "ok  2  $(cat "$tmp/err")"
    fi
}
expect "--reference" "passive,,x"
expect "--reference" ",passive"
expect "--reference" "passive,"
expect "at most 4" "passive,pid,mpc,fuzzy_pid,plugins/skyhook.lua"

finish
