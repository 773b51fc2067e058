#!/usr/bin/env python3
"""test_plots.py -- the figures of run, road, frf, psd, merge, lab 5's rule
surfaces and cablab plot, as files (and run --csv --every, the other way the
run's series leave the program).

Each --plot writes PNG and SVG (and one PDF).  A figure must be 16:9 at
1600 x 900 (the PDF 10 x 5.625 in with 10 pt text), not be blank, and hold
one trace colour per controller (per input for frf): the colours are read
from the SVG, where gnuplot names them, and each must also be drawn in the
PNG.  Greys are axes, grid and the passive reference.  What a figure says is
read from its gnuplot script (CABLAB_PLOT_SCRIPT): the title names the
--set overrides, a panel of round-off (a bump's roll) has a fixed range and
"no motion", the frf phase is unwrapped, the run's time axis ends with its
data.  Usage: test_plots.py CABLAB (run from the source root); 77 (skipped)
without gnuplot.
"""
import math
import os
import re
import shutil
import struct
import subprocess
import sys
import tempfile
import zlib

CABLAB = sys.argv[1]
failed = 0
if not shutil.which("gnuplot"):
    print("skip: gnuplot is not installed")
    sys.exit(77)


def check(ok, what):
    global failed
    print(("ok   " if ok else "FAIL ") + what)
    failed += not ok


def png_pixels(path):
    """(width, height, set of (r, g, b)) of an 8-bit RGB or RGBA PNG."""
    data = open(path, "rb").read()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG"
    pos, idat, w = 8, b"", 0
    while pos < len(data):
        n, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + n]
        if kind == b"IHDR":
            w, h, depth, ctype = struct.unpack(">IIBB", body[:10])
            assert depth == 8 and ctype in (2, 6), "PNG type %d/%d" % (depth, ctype)
            bpp = 3 if ctype == 2 else 4
        elif kind == b"IDAT":
            idat += body
        pos += 12 + n
    raw, stride = zlib.decompress(idat), w * bpp
    prev, colours = bytearray(stride), set()
    for y in range(h):
        f, line = raw[y * (stride + 1)], bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - bpp] if i >= bpp else 0
            b, c = prev[i], prev[i - bpp] if i >= bpp else 0
            if f == 1:
                line[i] = (line[i] + a) & 255
            elif f == 2:
                line[i] = (line[i] + b) & 255
            elif f == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        colours.update(bytes(line[i:i + 3]) for i in range(0, stride, bpp))
        prev = line
    return w, h, {tuple(c) for c in colours}


def svg_colours(path):
    """The non-grey colours of strokes and fills in a gnuplot SVG."""
    text = open(path).read()
    found = set()
    for r, g, b in re.findall(r"rgb\(\s*(\d+),\s*(\d+),\s*(\d+)\)", text):
        c = (int(r), int(g), int(b))
        if not (c[0] == c[1] == c[2]):
            found.add(c)
    for h in re.findall(r"#([0-9a-fA-F]{6})\b", text):
        c = tuple(int(h[i:i + 2], 16) for i in (0, 2, 4))
        if not (c[0] == c[1] == c[2]):
            found.add(c)
    return found


def script_of(args, tmp, name):
    """Runs cablab with args and CABLAB_PLOT_SCRIPT set: (exit status,
    stderr, the script's lines)."""
    path = os.path.join(tmp, name + ".gp")
    r = subprocess.run([CABLAB] + args, capture_output=True, text=True,
                       env=dict(os.environ, CABLAB_PLOT_SCRIPT=path))
    lines = open(path).read().splitlines() if os.path.exists(path) else []
    return r.returncode, r.stderr, lines


def block(lines, name):
    """The rows of datablock $name in a script, as lists of floats."""
    start = lines.index("$%s << EOD" % name) + 1
    end = lines.index("EOD", start)
    return [[float(x) for x in l.split()] for l in lines[start:end] if l.strip()]


def title_of(lines):
    """The text of the figure's title (set multiplot title '...')."""
    for l in lines:
        m = re.match(r"set multiplot title '(.*)'$", l)
        if m:
            return m.group(1).replace("''", "'")
    return None


def panel_ranges(lines, datablock):
    """(column, y range or None, "no motion" shown) of every plot of a column
    of $datablock, in order: the last set yrange and label 99 before it."""
    yr, still, out = None, False, []
    for l in lines:
        for cmd in l.split("; "):
            m = re.match(r"set yrange \[([^:]+):([^\]]+)\]", cmd)
            if m:
                yr = (float(m.group(1)), float(m.group(2)))
            if cmd.startswith("set label 99 'no motion'"):
                still = True
            if cmd == "unset label 99":
                still = False
        if l.startswith("plot "):
            cols = [int(c) for c in re.findall(r"\$%s using 1:(\d+) with lines lw 1 lc rgb '#(?!c0c0c0)" % datablock, l)]
            for c in cols:
                out.append((c, yr, still))
    return out


def figure(name, args, width, height, ntraces, tmp, exact=True):
    svg, png = os.path.join(tmp, name + ".svg"), os.path.join(tmp, name + ".png")
    for out in (svg, png):
        r = subprocess.run([CABLAB] + args + ["--plot", out], capture_output=True, text=True)
        check(r.returncode == 0, "%s --plot %s exits 0 %s" % (name, os.path.basename(out), r.stderr[-300:]))
    if failed:
        return
    w, h, px = png_pixels(png)
    check((w, h) == (width, height) and 16 * h == 9 * w, "%s PNG is %dx%d, 16:9 (%dx%d)" % (name, width, height, w, h))
    check(os.path.getsize(png) > 20000, "%s PNG has %d bytes" % (name, os.path.getsize(png)))
    check(len(px) > 50, "%s PNG is not blank (%d colours)" % (name, len(px)))
    cols = svg_colours(svg)
    if exact:
        check(len(cols) == ntraces, "%s SVG: %d trace colours for %d traces" % (name, len(cols), ntraces))
    else:
        check(len(cols) >= ntraces, "%s SVG: %d trace colours, at least %d" % (name, len(cols), ntraces))
    missing = [c for c in cols if c not in px]
    check(not missing, "%s PNG draws every trace colour of the SVG (missing %s)" % (name, missing))


with tempfile.TemporaryDirectory() as tmp:
    W, H = 1600, 900
    ctrls = ["passive", "pid", "plugins/skyhook.lua"]
    scn = ["scenarios/paper_class_a.lua", "--set", "duration=4", "--set", "controllers=" + ",".join(ctrls)]
    figure("run", ["run"] + scn, W, H, len(ctrls), tmp)
    figure("psd", ["psd"] + scn, W, H, len(ctrls), tmp)
    figure("frf", ["frf", "--points", "120"], W, H, 5, tmp)
    # the estimate, the class band and the set line: two colours at least
    figure("road", ["road", "--class", "C", "--speed", "10", "--duration", "60"], W, H, 2, tmp, exact=False)
    five = ["passive", "pid", "fuzzy_pid", "mpc", "plugins/skyhook.lua"]
    figure("run5", ["run", "scenarios/paper_class_a.lua", "--set", "duration=2", "--set",
                    "controllers=" + ",".join(five)], W, H, len(five), tmp)
    figure("window", ["run", "scenarios/paper_class_a.lua", "--set", "duration=3", "--window", "1:2"], W, H, len(five),
           tmp)
    # merge --plot: a 2-point sweep over 2 seeds, one colour per controller;
    # the change drawn with the table's sign (a reduction is below zero) and
    # the swept setting's unit on the axis
    jsonl = os.path.join(tmp, "sweep.jsonl")
    with open(jsonl, "w") as out:
        r = subprocess.run([CABLAB, "run", "scenarios/paper_class_a.lua", "--set", "duration=2", "--set",
                            "controllers=" + ",".join(ctrls), "--sweep", "road.speed=5,10", "--seeds", "2",
                            "-j", "2", "--jsonl"], stdout=out)
    check(r.returncode == 0, "run --sweep --seeds 2 --jsonl exits 0")
    figure("merge", ["merge", jsonl], W, H, len(ctrls), tmp)
    rc, err, gp = script_of(["merge", jsonl, "--plot", os.path.join(tmp, "m.png")], tmp, "merge")
    csvrows = subprocess.run([CABLAB, "merge", jsonl, "--csv"], capture_output=True, text=True).stdout.splitlines()
    head = csvrows[0].split(",")
    pid = [l.split(",") for l in csvrows[1:] if l.split(",")[2] == "pid"]
    red = float(pid[0][head.index("rms.heave_reduction_pct")]) if pid else 0
    drawn = block(gp, "red")[0][1 + 2 * (1 * 3 + 0)] if rc == 0 else 0
    check(red > 0 and abs(drawn + red) < 1e-6 * red, "merge: pid's heave change drawn as %.2f %%, the table's "
          "-%.2f %% (a reduction below zero)" % (drawn, red))
    check(any(l.startswith("set xlabel 'road.speed [m/s]'") for l in gp), "merge: the swept axis says its unit")
    bad = os.path.join(tmp, "merge.gif")
    r = subprocess.run([CABLAB, "merge", jsonl, "--plot", bad], capture_output=True, text=True)
    check(r.returncode == 2 and not r.stdout and not os.path.exists(bad) and ".png, .svg or .pdf" in r.stderr,
          "merge --plot merge.gif is refused with exit 2 before merging, nothing written")

    # lab 5's rule surfaces: a diverging palette, so colours are not counted
    lab5 = os.path.join(tmp, "lab5.png")
    rc, err, gp = script_of(["lab", "5", "--answers", "--plot", lab5], tmp, "lab5")
    check(rc == 0 and png_pixels(lab5)[:2] == (W, H), "lab 5 --answers --plot draws the surfaces " + err[-200:])
    cb = [l for l in gp if l.startswith("set cblabel")]
    check(len(cb) == 3 and all("[N" in l for l in cb), "lab 5: each colour bar says its quantity and unit %s" % cb)
    visits = block(gp, "visit") if "$visit << EOD" in gp else []
    check(len(visits) > 1000 and any(abs(v[1]) > 0 for v in visits),
          "lab 5: the (e, ec) of the run are drawn on the maps (%d)" % len(visits))

    # what ran, in the title: the scenario's name and the --set overrides
    bump = ["scenarios/paper_bump.lua", "--set", "road.speed=20", "--set", "duration=3"]
    rc, err, gp = script_of(["run"] + bump + ["--plot", os.path.join(tmp, "bump.png")], tmp, "bump")
    t = title_of(gp)
    check(rc == 0 and t == "Paper: 5 cm bump · road.speed=20 · duration=3",
          "run: the title names the overrides (%s)" % t)
    # the name must not say a speed the override changes: the header says
    # the speed once, from the field, and no shipped scenario's name has one
    head = subprocess.run([CABLAB, "run"] + bump, capture_output=True, text=True).stdout.splitlines()[:2]
    speeds = [(f, n) for f in sorted(os.listdir("scenarios")) + ["labs/" + f for f in os.listdir("scenarios/labs")]
              if f.endswith(".lua") for n in re.findall(r'name = "([^"]*)"', open("scenarios/" + f).read())
              if re.search(r"\d\s*(m/s|km/h)", n)]
    check(len(head) == 2 and "m/s" not in head[0] and " 20.0 m/s" in head[1] and not speeds,
          "run: the header says the speed that ran, 20 m/s, once %s; names with a speed: %s" % (head, speeds))
    # a bump across both tracks: roll is round-off, 1e-12, and no panel may
    # be scaled onto it; heave and pitch are motion
    panels = panel_ranges(gp, "trace")
    roll = [p for p in panels if (p[0] - 2) % 3 == 2]
    moving = [p for p in panels if (p[0] - 2) % 3 != 2]
    check(len(roll) == 5 and all(p[2] and p[1] and p[1][1] - p[1][0] >= 2e-4 for p in roll),
          "bump: every roll panel is 'no motion' on a fixed range of 2e-4 at least %s" % roll[:1])
    check(len(moving) == 10 and all(not p[2] and p[1][1] - p[1][0] > 1 for p in moving),
          "bump: heave and pitch panels scale to their motion %s" % moving[:1])
    data = block(gp, "trace")
    check(data and max(abs(r[1 + 3 * i + 2]) for r in data for i in range(5)) < 1e-6,
          "bump: the roll drawn flat is indeed round-off")
    check(any(l.startswith("set label 1 'settle'") for l in gp), "run: the settle line is labelled")
    check(any("set xrange [0:3]" in l for l in gp), "run: the time axis ends with the run (3 s)")
    rc, err, gp = script_of(["psd"] + bump + ["--plot", os.path.join(tmp, "bump_psd.png")], tmp, "bump_psd")
    check(rc == 0 and title_of(gp) == "Paper: 5 cm bump · road.speed=20 · duration=3"
          and sum("'no motion'" in l for l in gp) == 1, "psd: the overrides in the title, roll said to be still")
    rc, err, gp = script_of(["frf", "scenarios/paper_bump.lua", "--set", "road.speed=20", "--points", "60",
                             "--plot", os.path.join(tmp, "bump_frf.png")], tmp, "bump_frf")
    t = title_of(gp) or ""
    check(rc == 0 and "5 cm bump · road.speed=20" in t, "frf: the overrides in the title (%s)" % t)

    # --window: the traces of that time only, the axis on it
    rc, err, gp = script_of(["run", "scenarios/paper_class_a.lua", "--set", "duration=4", "--set",
                             "controllers=passive", "--plot", os.path.join(tmp, "w.png"), "--window", "1.5:2.5"],
                            tmp, "window")
    ts = [r[0] for r in block(gp, "trace")] if rc == 0 else []
    check(ts and 1.5 - 1e-9 <= ts[0] < 1.51 and 2.49 < ts[-1] <= 2.5 + 1e-9 and any("set xrange [1.5:2.5]" in l for l in gp),
          "run --window 1.5:2.5: samples and axis in the window (%s..%s)" % (ts[:1], ts[-1:]))
    r = subprocess.run([CABLAB, "run", "scenarios/paper_class_a.lua", "--window", "1:2"], capture_output=True, text=True)
    check(r.returncode == 2 and "--plot" in r.stderr, "--window without --plot is refused")
    r = subprocess.run([CABLAB, "run", "scenarios/paper_class_a.lua", "--plot", os.path.join(tmp, "x.png"),
                        "--window", "3:2"], capture_output=True, text=True)
    check(r.returncode == 2 and "T1" in r.stderr and not os.path.exists(os.path.join(tmp, "x.png")),
          "--window 3:2 is refused, nothing written")

    # frf: the phase is unwrapped, no step of more than 180 degrees between
    # neighbouring frequencies (the default truck's heave turns past -180)
    rc, err, gp = script_of(["frf", "--points", "200", "--plot", os.path.join(tmp, "ph.png")], tmp, "phase")
    rows = block(gp, "frf") if rc == 0 else []
    worst, turned = 0.0, 0.0
    for c in range(5):
        for i in range(5):
            col = 2 + 2 * (c * 5 + i)
            ph = [r[col] for r in rows]
            for a, b in zip(ph, ph[1:]):
                if a == a and b == b:    # not NaN
                    worst = max(worst, abs(b - a))
            turned = max([turned] + [abs(x) for x in ph if x == x])
    check(rows and worst <= 180 and turned > 180,
          "frf: the phase is unwrapped (largest step %.1f deg, it turns to %.0f deg)" % (worst, turned))

    pdf = os.path.join(tmp, "frf.pdf")
    rc, err, gp = script_of(["frf", "--points", "50", "--plot", pdf], tmp, "pdf")
    data = open(pdf, "rb").read() if rc == 0 else b""
    box = re.search(rb"/MediaBox \[\s*0 0 ([\d.]+) ([\d.]+)\s*\]", data)
    size = (float(box.group(1)), float(box.group(2))) if box else None
    # pdfcairo draws text at half its size unless told otherwise
    font = [float(m) * (1 if "fontscale 1" in l else 0.5) for l in gp if l.startswith("set terminal")
            for m in re.findall(r"font 'sans,([\d.]+)'", l)]
    check(data[:5] == b"%PDF-" and size and abs(size[0] - 720) < 1 and abs(size[1] - 405) < 1 and font and font[0] >= 10,
          "frf --plot .pdf is a slide: 10 x 5.625 in (%s pt), text %s pt" % (size, font))
    bad = os.path.join(tmp, "x.jpg")
    r = subprocess.run([CABLAB, "frf", "--plot", bad], capture_output=True, text=True)
    check(r.returncode == 2 and not os.path.exists(bad) and ".png, .svg or .pdf" in r.stderr,
          "--plot x.jpg is refused with exit 2, nothing written")
    # gnuplot missing: a clear message, exit 2, and no file
    r = subprocess.run([CABLAB, "frf", "--points", "20", "--plot", os.path.join(tmp, "none.png")],
                       capture_output=True, text=True, env=dict(os.environ, PATH="/nonexistent"))
    check(r.returncode == 2 and "gnuplot" in r.stderr and not os.path.exists(os.path.join(tmp, "none.png")),
          "without gnuplot: exit 2 and a message naming it " + r.stderr.strip()[:120])

    # run --csv --every N: one row every N steps (2000 steps, every 100)
    csv = os.path.join(tmp, "every.csv")
    r = subprocess.run([CABLAB, "run", "scenarios/paper_class_a.lua", "--set", "duration=2", "--set",
                        "controllers=passive", "--csv", csv, "--every", "100"], capture_output=True, text=True)
    rows = open(csv).read().splitlines() if r.returncode == 0 else []
    check(len(rows) == 21 and rows[0].startswith("t,q1"), "run --csv --every 100: header and 20 rows (%d)" % len(rows))

    # cablab plot: a TUI export (key e) and a run --csv.  The export is
    # written as src/tui/hist.c writes one: t with 3 decimals, NAME_AXIS
    # columns, an empty cell where a lane was off.
    tui = os.path.join(tmp, "cablab-export-20260101-120000.csv")
    with open(tui, "w") as f:
        f.write("t,passive_heave,passive_pitch,passive_roll,\"my,ctrl_heave\",\"my,ctrl_pitch\",\"my,ctrl_roll\"\n")
        for k in range(1, 301):
            t = 0.02 * k
            off = 100 <= k < 120
            f.write("%.3f,%.6g,%.6g,%.6g,%s\n" % (t, 0.3 * math.sin(7 * t), 0.1 * math.sin(9 * t), 0.05 * math.cos(5 * t),
                    ",," if off else "%.6g,%.6g,%.6g" % (0.2 * math.sin(7 * t), 0.05 * math.sin(9 * t), 0.02 * math.cos(5 * t))))
    out = os.path.join(tmp, "tui.svg")
    rc, err, gp = script_of(["plot", tui, "--out", out], tmp, "tui")
    rows = block(gp, "trace") if rc == 0 else []
    check(rc == 0 and len(rows) == 300 and len(rows[0]) == 7 and len(svg_colours(out)) == 2,
          "plot of a TUI export: two controllers, every row %s" % err[-200:])
    check(rows and sum(r[4] != r[4] for r in rows) == 20, "plot of a TUI export: a lane that was off draws nothing")
    check(rc == 0 and "tui" not in (title_of(gp) or "") and "cablab-export-20260101-120000.csv" in (title_of(gp) or ""),
          "plot: the title names the file")
    rc, err, _ = script_of(["plot", tui], tmp, "tui_default")
    check(rc == 0 and png_pixels(tui[:-4] + ".png")[:2] == (W, H), "plot FILE.csv writes FILE.png by default")
    runcsv = os.path.join(tmp, "series.csv")
    r = subprocess.run([CABLAB, "run"] + scn + ["--csv", runcsv, "--units", "--every", "10"], capture_output=True)
    out = os.path.join(tmp, "series.svg")
    rc, err, gp = script_of(["plot", runcsv, "--out", out, "--window", "1:3"], tmp, "series")
    rows = block(gp, "trace") if rc == 0 else []
    check(r.returncode == 0 and rc == 0 and len(svg_colours(out)) == len(ctrls) and len(rows[0]) == 1 + 3 * len(ctrls)
          and 1 <= rows[0][0] and rows[-1][0] <= 3, "plot of a run --csv --units, --window 1:3 %s" % err[-200:])
    bad = os.path.join(tmp, "notours.csv")
    open(bad, "w").write("t,az\n0,1\n1,2\n")
    r = subprocess.run([CABLAB, "plot", bad], capture_output=True, text=True)
    check(r.returncode == 2 and "NAME_heave" in r.stderr and not os.path.exists(bad[:-4] + ".png"),
          "plot of a CSV without a controller's columns: exit 2, named, nothing written")
    open(bad, "w").write("t,a_heave,a_pitch,a_roll\n0,1,2,3\n1,2,x,3\n")
    r = subprocess.run([CABLAB, "plot", bad], capture_output=True, text=True)
    check(r.returncode == 2 and "notours.csv:3: column 3" in r.stderr, "plot: a bad cell is named by line and column "
          + r.stderr.strip())
    r = subprocess.run([CABLAB, "plot", runcsv, "--window", "50:60"], capture_output=True, text=True)
    check(r.returncode == 2 and "no row" in r.stderr, "plot --window outside the file: exit 2")

print("test_plots: %s (%d failed checks)" % ("passed" if not failed else "FAILED", failed))
sys.exit(1 if failed else 0)
