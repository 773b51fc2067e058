#!/usr/bin/env python3
"""test_plots.py -- the figures of run, road, frf, psd and merge, as files (and
run --csv --every, the other way the run's series leave the program).

Each --plot writes PNG and SVG (and one PDF).  A figure must have the
size asked, not be blank, and hold one trace colour per controller (per
input for frf): the colours are read from the SVG, where gnuplot names
them, and each must also be drawn in the PNG.  Greys are axes and grid.
Usage: test_plots.py CABLAB (run from the source root); 77 (skipped)
without gnuplot.
"""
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


def figure(name, args, width, height, ntraces, tmp, exact=True):
    svg, png = os.path.join(tmp, name + ".svg"), os.path.join(tmp, name + ".png")
    for out in (svg, png):
        r = subprocess.run([CABLAB] + args + ["--plot", out], capture_output=True, text=True)
        check(r.returncode == 0, "%s --plot %s exits 0 %s" % (name, os.path.basename(out), r.stderr[-300:]))
    if failed:
        return
    w, h, px = png_pixels(png)
    check((w, h) == (width, height), "%s PNG is %dx%d (%dx%d)" % (name, width, height, w, h))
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
    ctrls = ["passive", "pid", "plugins/skyhook.lua"]
    scn = ["scenarios/paper_class_a.lua", "--set", "duration=4", "--set", "controllers=" + ",".join(ctrls)]
    figure("run", ["run"] + scn, 1200, 1500, len(ctrls), tmp)
    figure("psd", ["psd"] + scn, 1000, 1300, len(ctrls), tmp)
    figure("frf", ["frf", "--points", "120"], 1200, 1500, 5, tmp)
    # the estimate, the class band and the set line: two colours at least
    figure("road", ["road", "--class", "C", "--speed", "10", "--duration", "60"], 1000, 700, 2, tmp, exact=False)
    five = ["passive", "pid", "fuzzy_pid", "mpc", "plugins/skyhook.lua"]
    figure("run5", ["run", "scenarios/paper_class_a.lua", "--set", "duration=2", "--set",
                    "controllers=" + ",".join(five)], 1200, 1500, len(five), tmp)

    # merge --plot: a 2-point sweep over 2 seeds, one colour per controller
    jsonl = os.path.join(tmp, "sweep.jsonl")
    with open(jsonl, "w") as out:
        r = subprocess.run([CABLAB, "run", "scenarios/paper_class_a.lua", "--set", "duration=2", "--set",
                            "controllers=" + ",".join(ctrls), "--sweep", "road.speed=5,10", "--seeds", "2",
                            "-j", "2", "--jsonl"], stdout=out)
    check(r.returncode == 0, "run --sweep --seeds 2 --jsonl exits 0")
    figure("merge", ["merge", jsonl], 1000, 1200, len(ctrls), tmp)
    bad = os.path.join(tmp, "merge.gif")
    r = subprocess.run([CABLAB, "merge", jsonl, "--plot", bad], capture_output=True, text=True)
    check(r.returncode == 2 and not r.stdout and not os.path.exists(bad) and ".png, .svg or .pdf" in r.stderr,
          "merge --plot merge.gif is refused with exit 2 before merging, nothing written")

    pdf = os.path.join(tmp, "frf.pdf")
    r = subprocess.run([CABLAB, "frf", "--points", "50", "--plot", pdf], capture_output=True)
    check(r.returncode == 0 and open(pdf, "rb").read(5) == b"%PDF-", "frf --plot .pdf writes a PDF")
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

print("test_plots: %s (%d failed checks)" % ("passed" if not failed else "FAILED", failed))
sys.exit(1 if failed else 0)
