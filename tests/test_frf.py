#!/usr/bin/env python3
"""test_frf.py -- `cablab frf --json` against `cablab modes` and statics.

The cab heave response to the in-phase input of all four wheels (the
displacement transmissibility, which is also cab heave acceleration per
road acceleration) must peak within 3 % of the mode `cablab modes` calls
cab heave where that mode stands apart: on the paper's truck read
literally (its frame heave at 3.7 Hz, twice the cab's 1.85 Hz), and with a
heavier cab.  (On the default truck the frame heave at 3.3 Hz and the
cab's 1.9 Hz, damped at 0.26 and 0.37, merge into one peak near 2.2 Hz, so
the peak is not one mode's.) its low-frequency
limit must be 1 (the truck rides up and down with the road), with or
without the rear delay of a scenario, and the four wheels' shares must add
up to it.  Usage: test_frf.py CABLAB (run from the source root).
"""
import cmath
import json
import math
import subprocess
import sys

CABLAB = sys.argv[1]
failed = 0


def check(ok, what):
    global failed
    print(("ok   " if ok else "FAIL ") + what)
    failed += not ok


def cablab(*args):
    r = subprocess.run([CABLAB] + list(args), capture_output=True, text=True)
    if r.returncode:
        sys.exit("cablab %s: exit %d: %s" % (" ".join(args), r.returncode, r.stderr))
    return json.loads(r.stdout)


def response(doc, inp, out):
    return next(r for r in doc["responses"] if r["input"] == inp and r["output"] == out)


LITERAL = ["--set", "vehicle.tire_fit_unit=mm", "--set", "vehicle.frame_pitch_inertia=813",
           "--set", "vehicle.susp_spring_front=300e3", "--set", "vehicle.susp_spring_rear=450e3",
           "--set", "vehicle.mount_spring_front=60e3", "--set", "vehicle.mount_spring_rear=40e3"]
for sets in (LITERAL, LITERAL + ["--set", "vehicle.cab_mass=1200"]):
    modes = cablab("modes", "--json", *sets)["modes"]
    heave = next(m["freq_hz"] for m in modes if m["dominant"] == "cab heave")
    doc = cablab("frf", "--json", "--fmin", "0.3", "--fmax", "10", "--points", "600", *sets)
    r = response(doc, "all", "cab_heave")
    f, mag = doc["freq_hz"], r["mag"]
    # the grid's own maximum, independent of the program's refinement
    k = max(range(len(mag)), key=lambda i: mag[i])
    label = "literal truck" + (" with a 1200 kg cab" if "vehicle.cab_mass=1200" in sets else "")
    check(abs(f[k] / heave - 1) < 0.03, "%s: grid peak %.3f Hz within 3 %% of the cab heave mode %.3f Hz (%+.1f %%)"
          % (label, f[k], heave, 100 * (f[k] / heave - 1)))
    check(abs(r["peak_hz"] / heave - 1) < 0.03, "%s: peak_hz %.3f Hz within 3 %% of %.3f Hz"
          % (label, r["peak_hz"], heave))
    check(abs(r["peak_hz"] - f[k]) <= f[k + 1] - f[k - 1], "%s: the refined peak lies beside the grid's" % label)

for args in ([], ["scenarios/paper_class_a.lua"]):
    doc = cablab("frf", "--json", "--fmin", "0.001", "--fmax", "0.01", "--points", "3", *args)
    t = response(doc, "all", "cab_heave")["mag"][0]
    label = args[0] if args else "default truck"
    check(abs(t - 1) < 1e-4, "%s: |cab heave / road| at 0.001 Hz is %.6f (1)" % (label, t))
    # a rear wheel's share is negative (the frame pitches the cab forward of
    # the rear axle down), so the shares add as complex numbers
    shares = abs(sum(cmath.rect(r["mag"][0], math.radians(r["phase_deg"][0]))
                     for r in (response(doc, q, "cab_heave") for q in ("q1", "q2", "q3", "q4"))))
    check(abs(shares - 1) < 1e-3, "%s: the four wheels' shares add up to %.6f" % (label, shares))
    travel = response(doc, "all", "mount_travel_1")["mag"][0]
    check(travel < 1e-3, "%s: mount travel per metre of road at 0.001 Hz %.2e (0: the truck moves whole)"
          % (label, travel))
    acc = response(doc, "all", "cab_heave_acc")["mag"][0]
    w2 = (2 * math.pi * 0.001) ** 2
    check(abs(acc / w2 - 1) < 1e-3, "%s: heave acceleration is w^2 times the displacement there" % label)

delayed = cablab("frf", "scenarios/paper_class_a.lua", "--json", "--points", "50")
check(delayed["rear_delay_s"] > 0, "a scenario delays the rear wheels by %.3f s" % delayed["rear_delay_s"])
check(cablab("frf", "--json", "--points", "50")["rear_delay_s"] == 0, "no scenario: in phase, no delay")

print("test_frf: %s (%d failed checks)" % ("passed" if not failed else "FAILED", failed))
sys.exit(1 if failed else 0)
