"""test_progress.py -- the progress line of the long commands (progress.h):
with stderr a pseudo-terminal, a --jsonl sweep on two processes, merge,
tune and a long road each draw "cablab CMD: UNIT k/n, ... elapsed" in
place and end with one final line ("cablab run: 3 runs in 1.2 s"); with
stderr a pipe they write nothing there, and stdout is the same bytes
either way (but for a sweep's timings).  A message during the line (merge of a junk line) stands on
a line of its own, with no tally after it."""
import json
import os
import pty
import re
import subprocess
import sys
import tempfile

cablab = sys.argv[1]
failures = 0
SCENARIO = "scenarios/paper_class_a.lua"


def check(cond, what):
    global failures
    print(("  ok   " if cond else "  FAIL ") + what)
    failures += not cond


def on_tty(args):
    """Runs cablab ARGS with stderr a pseudo-terminal; (status, stdout, what
    the terminal got, its visible lines: each line as left after its last \\r)."""
    master, slave = pty.openpty()
    p = subprocess.Popen([cablab] + args, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE, stderr=slave)
    os.close(slave)
    got = b""
    while True:
        try:
            chunk = os.read(master, 65536)
        except OSError:     # EIO: the child closed its end
            break
        if not chunk:
            break
        got += chunk
    out = p.stdout.read()
    p.wait()
    os.close(master)
    text = got.decode().replace("\r\n", "\n")
    visible = [l.split("\r")[-1].rstrip() for l in text.split("\n") if l.split("\r")[-1].strip()]
    return p.returncode, out, text, visible


def on_pipe(args):
    p = subprocess.run([cablab] + args, stdin=subprocess.DEVNULL, capture_output=True)
    return p.returncode, p.stdout, p.stderr.decode()


def same(out):
    """What must not depend on where stderr goes: the bytes, but of JSON
    lines only each variant's RMS figures (the timings are the machine's)."""
    if not out.startswith(b"{"):
        return out
    lines = [json.loads(l) for l in out.splitlines()]
    return [(l["variant"]["index"], [(r["controller"], r["rms"]) for r in l["run"]["results"]]) for l in lines]


def progressed(name, args, cmd, unit, total, final_lines=1):
    rc, out, text, visible = on_tty(args)
    prc, pout, perr = on_pipe(args)
    check(rc == 0 and prc == 0, f"{name}: exit {rc} on a terminal, {prc} through a pipe")
    check(re.search(r"\rcablab %s: %s \d+/%d, ([^\r]*, )?[0-9.]+ (s|min) elapsed" % (cmd, unit, total), text),
          f"{name}: the line counts {unit}s of {total} in place: {text[:160]!r}")
    final = r"cablab %s: %d %ss in [0-9.]+ (s|min)$" % (cmd, total, unit)
    check(any(re.match(final, l) for l in visible[-final_lines:]), f"{name}: a final line: {visible[-final_lines:]}")
    check("\r" not in perr and not re.search(final, perr, re.M) and f"{unit} 1/" not in perr,
          f"{name}: no progress through a pipe: {perr[:160]!r}")
    check(same(out) == same(pout), f"{name}: stdout the same on a terminal and through a pipe")
    return out


with tempfile.TemporaryDirectory() as tmp:
    sweep = progressed("run --jsonl", ["run", SCENARIO, "--set", "duration=2", "--seeds", "3", "--jsonl", "-j", "2"],
                       "run", "run", 3)
    jsonl = os.path.join(tmp, "s.jsonl")
    with open(jsonl, "wb") as f:
        f.write(sweep)
    progressed("merge", ["merge", jsonl], "merge", "line", 3)
    # tune's summary follows its search: the tally is among its last lines
    progressed("tune", ["tune", SCENARIO, "--controller", "pid", "--set", "duration=2", "--evaluations", "5",
                        "-j", "2"], "tune", "evaluation", 5, final_lines=4)
    # a record of more than a million samples
    progressed("road", ["road", "--class", "A", "--speed", "10", "--duration", "501", "--dt", "0.0005",
                        "--seed", "3", "--psd"], "road", "sample", 1002001, final_lines=20)

    junk = os.path.join(tmp, "junk.jsonl")
    with open(junk, "wb") as f:
        f.write(sweep.splitlines(keepends=True)[0] + b"junk\n")
    rc, _, _, visible = on_tty(["merge", junk])
    check(rc == 2 and visible == [f"cablab merge: {junk}:2: not a JSON line of `cablab run --jsonl`"],
          f"merge of a junk line: the message alone on its line, no tally: {visible}")

print(f"test_progress: {'FAILED' if failures else 'passed'} ({failures} failed checks)")
sys.exit(1 if failures else 0)
