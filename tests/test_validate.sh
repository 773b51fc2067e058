#!/usr/bin/env bash
# test_validate.sh -- `cablab validate` and vehicle sets against what the
# physics and the interfaces promise (docs/validate.md):
#   - the low-speed heave cancellation of the pade coherence: the cab heave
#     RMS at 20 and 60 km/h under each option, against the sqrt(u) scaling
#     a linear system on an ISO 8608 road (temporal PSD proportional to u
#     at every frequency) predicts when the two tracks do not depend on u;
#   - --measured-rms and --measured FILE agree on a synthetic record;
#   - --sensor: the signal is z'' + x th'' + y ph'', so the squared RMS is a
#     quadratic in x (and in y) whose x^2 term is the pitch (roll) variance:
#     moving the sensor both ways adds on average, and three positions
#     predict a fourth;
#   - the shipped set validated reaches A_c >= 95 % at both training
#     points, every fitted value inside the bounds its record states, and
#     scenarios load a set by name and by require;
#   - bad input exits 2 with one line naming the mistake.
# No expected figure is typed in: every comparison is between runs.
#
# usage: test_validate.sh CABLAB   (run from the source root)
set -u
. "$(dirname "$0")/shlib.sh" "$@"
cablab=$(cd "$(dirname "$cablab")" && pwd)/$(basename "$cablab")   # the scenario checks run elsewhere

# the training points of the paper's road test
M20=0.26183
M60=0.45766

# json FIELD ARGS...: the field of validate --json
json() {
    local field=$1
    shift
    "$cablab" validate "$@" --json 2>"$tmp/err" | python3 -c "import json,sys; print(json.load(sys.stdin)['$field'])" ||
        { fail "validate $*: $(cat "$tmp/err")"; echo nan; }
}

# ---- coherence: heave RMS at 20 and 60 km/h, ratio against sqrt(3) -------
echo "coherence    S(20 km/h)  S(60 km/h)  ratio  sqrt(60/20)"
declare -A r20 r60
for c in pade independent wavelength; do
    r20[$c]=$(json simulated_rms --measured-rms 1 --speed 20 --ruler-mm 3 --coherence $c --seeds 4)
    r60[$c]=$(json simulated_rms --measured-rms 1 --speed 60 --ruler-mm 3 --coherence $c --seeds 4)
    python3 -c "print('%-12s %10.4f  %10.4f  %5.2f  %5.2f' % ('$c', ${r20[$c]}, ${r60[$c]}, ${r60[$c]}/${r20[$c]}, 3**0.5))"
done
python3 - "${r20[pade]}" "${r60[pade]}" "${r20[independent]}" "${r60[independent]}" "${r20[wavelength]}" \
    "${r60[wavelength]}" <<'EOF' || fail "coherence: pade does not stand out as the low-speed cancellation"
import math, sys
p20, p60, i20, i60, w20, w60 = map(float, sys.argv[1:])
lin = math.sqrt(3)
dev = lambda a, b: abs(math.log((b / a) / lin))
# pade's all-pass right track is near anti-phase above u/(pi B): at 20 km/h
# the cab heave cancels, so its RMS there is well below both others'...
ok = p20 < 0.75 * i20 and p20 < 0.75 * w20
# ...and its growth with speed is far from sqrt(u), the others' near it
ok = ok and dev(p20, p60) > 2 * dev(i20, i60) and dev(p20, p60) > 2 * dev(w20, w60)
print("ok  pade heave at 20 km/h %.0f %% of independent, %.0f %% of wavelength; log-deviation from sqrt(u): "
      "pade %.2f, independent %.2f, wavelength %.2f" % (100 * p20 / i20, 100 * p20 / w20, dev(p20, p60),
                                                        dev(i20, i60), dev(w20, w60)))
sys.exit(0 if ok else 1)
EOF

# ---- --measured-rms against --measured FILE ------------------------------
rec=docs/examples/measured_20kmh.csv
m=$(json measured_rms --measured $rec --speed 20 --ruler-mm 3)
s_file=$(json simulated_rms --measured $rec --speed 20 --ruler-mm 3)
a_file=$(json accuracy_pct --measured $rec --speed 20 --ruler-mm 3)
d=$(json simulated_duration --measured $rec --speed 20 --ruler-mm 3)
s_rms=$(json simulated_rms --measured-rms "$m" --speed 20 --ruler-mm 3 --duration "$d")
a_rms=$(json accuracy_pct --measured-rms "$m" --speed 20 --ruler-mm 3 --duration "$d")
python3 -c "import sys; sys.exit(0 if abs($s_file - $s_rms) <= 1e-12 * $s_file and abs($a_file - $a_rms) < 1e-6 else 1)" &&
    echo "ok  --measured-rms $m agrees with --measured FILE: S $s_rms, A_c $a_rms %" ||
    fail "--measured-rms: S $s_rms, A_c $a_rms against the file's S $s_file, A_c $a_file"

# ---- --sensor: the pitch and roll terms ----------------------------------
at() { json simulated_rms --measured-rms 1 --speed 60 --ruler-mm 3 --coherence wavelength --sensor "$1"; }
s0=$(at 0,0)
for axis in x y; do
    if [ $axis = x ]; then p=0.5,0 n=-0.5,0 f=1,0; else p=0,0.5 n=0,-0.5 f=0,1; fi
    sp=$(at $p) sn=$(at $n) sf=$(at $f)
    python3 - "$s0" "$sp" "$sn" "$sf" $axis <<'EOF' || fail "--sensor $axis: not z'' + $axis term"
import sys
s0, sp, sn, sf = (float(v) ** 2 for v in sys.argv[1:5])
h = 0.5
var = (sp + sn - 2 * s0) / (2 * h * h)       # variance of the pitch (roll) acceleration, band-passed
cov = (sp - sn) / (4 * h)                    # its covariance with the heave
pred = s0 + 2 * 1 * cov + 1 * var            # the squared RMS one metre out
print("ok  --sensor %s: RMS^2 at -0.5/0/+0.5 m %.5f %.5f %.5f; the %s term adds %.5f on average; at 1 m %.6f, "
      "the quadratic predicts %.6f" % (sys.argv[5], sn, s0, sp, "pitch" if sys.argv[5] == "x" else "roll",
                                       var * h * h, sf, pred))
sys.exit(0 if var > 0 and abs(sf - pred) <= 1e-6 * sf else 1)
EOF
done

# ---- the shipped calibrated set ------------------------------------------
set_file=lua/vehicles/validated.lua
for point in 20:$M20 60:$M60; do
    acc=$(json accuracy_pct --vehicle validated --measured-rms ${point#*:} --speed ${point%%:*} --ruler-mm 3)
    python3 -c "import sys; sys.exit(0 if $acc >= 95 else 1)" &&
        echo "ok  validated at ${point%%:*} km/h: A_c $acc %" ||
        fail "validated at ${point%%:*} km/h: A_c $acc % < 95 %"
done
python3 - $set_file <<'EOF' || fail "$set_file: a fitted value outside its bounds"
import re, sys
n = 0
for line in open(sys.argv[1]):
    m = re.match(r"-- (\w+) ([-0-9.e+]+), .*bounds ([-0-9.e+]+)-([-0-9.e+]+)", line)
    if m:
        v, lo, hi = map(float, m.groups()[1:])
        n += 1
        print("ok  %s = %g within %g-%g" % (m.group(1), v, lo, hi))
        if not lo < v < hi: sys.exit(1)
sys.exit(0 if n else 1)
EOF
# a scenario takes a set by name and by require; both give the same truck,
# not the default one (paper_literal: validated is the default itself)
printf 'return cablab.scenario { duration = 3, vehicle = "paper_literal" }\n' >"$tmp/name.lua"
printf 'return cablab.scenario { duration = 3, vehicle = require "vehicles.paper_literal" }\n' >"$tmp/req.lua"
printf 'return cablab.scenario { duration = 3 }\n' >"$tmp/def.lua"
heave() { (cd "$tmp" && "$cablab" run "$1" --json) | python3 -c "import json,sys; print(json.load(sys.stdin)['results'][0]['rms']['heave'])"; }
hn=$(heave name.lua) hr=$(heave req.lua) hd=$(heave def.lua)
[ -n "$hn" ] && [ "$hn" = "$hr" ] && [ "$hn" != "$hd" ] &&
    echo "ok  vehicle = \"paper_literal\" and require give heave RMS $hn (default $hd)" ||
    fail "scenario vehicle set: by name '$hn', by require '$hr', default '$hd'"

# ---- bad input -----------------------------------------------------------
expect() {  # expect WANT -- ARGS: exit 2, one line on stderr holding WANT
    local want=$1
    shift 2
    "$cablab" "$@" >"$tmp/out" 2>"$tmp/err" </dev/null
    local rc=$?
    if [ $rc -ne 2 ]; then fail "cablab $*: exit $rc, want 2: $(cat "$tmp/err")"
    elif [ "$(wc -l <"$tmp/err")" -ne 1 ]; then fail "cablab $*: want one line: $(cat "$tmp/err")"
    elif ! grep -qF -- "$want" "$tmp/err"; then fail "cablab $*: message lacks \"$want\": $(cat "$tmp/err")"
    else echo "ok  2  $(cat "$tmp/err")"
    fi
}
cal=(calibrate --ruler-mm 3 --out "$tmp/x.lua")
expect "the RMS -0.2 m/s^2 must be above 0" -- "${cal[@]}" --point 20:-0.2
expect "not KMH:RMS" -- "${cal[@]}" --point 20
expect "nosuch is no vehicle field" -- "${cal[@]}" --point 20:0.26 --fit susp_spring_front,nosuch
expect "tire_alpha is not a single number" -- "${cal[@]}" --point 20:0.26 --fit tire_alpha
expect "cannot hold: the lower must be below the upper" -- "${cal[@]}" --point 20:0.26 --fit mount_spring_rear:5e4:2e4
expect "cannot hold: cab_mass takes values in" -- "${cal[@]}" --point 20:0.26 --fit cab_mass:1:1e9
expect "cannot hold: sensor_y takes values in" -- "${cal[@]}" --point 20:0.26 --fit sensor_y:0:2
expect "lies outside the cab" -- "${cal[@]}" --point 20:0.26 --sensor 0,2
expect "lies outside the cab" -- validate --measured-rms 0.26 --speed 20 --ruler-mm 3 --sensor 1.5,0
expect "not X,Y" -- validate --measured-rms 0.26 --speed 20 --ruler-mm 3 --sensor 0.5
expect "--measured-rms: -0.26" -- validate --measured-rms -0.26 --speed 20 --ruler-mm 3
expect "--measured FILE or --measured-rms R, not both" -- validate --measured $rec --measured-rms 0.2 --speed 20 --ruler-mm 3
expect "--coherence: " -- validate --measured-rms 0.26 --speed 20 --ruler-mm 3 --coherence sideways
expect "--seeds: " -- validate --measured-rms 0.26 --speed 20 --ruler-mm 3 --seeds 0
expect "vehicle \"nosuch\"" -- validate --measured-rms 0.26 --speed 20 --ruler-mm 3 --vehicle nosuch
expect "--out FILE.lua is required" -- calibrate --ruler-mm 3 --point 20:0.26
[ -e "$tmp/x.lua" ] && fail "a refused calibration wrote $tmp/x.lua"

finish
