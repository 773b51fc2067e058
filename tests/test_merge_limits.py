"""test_merge_limits.py -- `cablab merge` on what is no `run --jsonl` file:
/dev/zero, a file with a line of 3 MiB, and a stream of one line of 1 GiB.
Each ends with exit status 2 and one message naming the file and the line,
and the 1 GiB line is refused in bounded memory (its peak RSS, from wait4,
under 100 MB).  The inputs are made here, not checked in."""
import os
import subprocess
import sys
import tempfile

cablab = sys.argv[1]
failures = 0
MAX_RSS_KB = 100 * 1024


def check(cond, what):
    global failures
    print(("  ok   " if cond else "  FAIL ") + what)
    failures += not cond


def merge(args, feed=None):
    """Runs merge; returns (status, stderr, peak RSS in kB).  feed, if given,
    is (chunk, count): written to stdin until merge stops reading."""
    p = subprocess.Popen([cablab, "merge"] + args, stdin=subprocess.PIPE if feed else subprocess.DEVNULL,
                         stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    if feed:
        chunk, count = feed
        try:
            for _ in range(count):
                p.stdin.write(chunk)
            p.stdin.close()
        except BrokenPipeError:
            pass
    err = p.stderr.read().decode()
    _, status, usage = os.wait4(p.pid, 0)
    p.returncode = os.waitstatus_to_exitcode(status)
    return p.returncode, err, usage.ru_maxrss


def refused(args, where, feed=None):
    rc, err, rss = merge(args, feed)
    check(rc == 2, f"{where}: exit status {rc}, want 2")
    check(err.count("\n") == 1 and f"{where}:" in err, f"{where}: one message naming it: {err.strip()}")
    return rss


with tempfile.TemporaryDirectory() as tmp:
    refused(["/dev/zero"], "/dev/zero:1")
    long_line = os.path.join(tmp, "long.jsonl")
    with open(long_line, "w") as f:
        f.write("\n" + "x" * (3 << 20) + "\n")
    refused([long_line], long_line + ":2")
    # 1 GiB in chunks of 1 MiB, never on disk
    rss = refused(["-"], "-:1", feed=(b"x" * (1 << 20), 1024))
    check(rss < MAX_RSS_KB, f"the 1 GiB line read in {rss} kB of RSS, under {MAX_RSS_KB} kB")
    # a line just within the limit is read (and refused as JSON, not as long)
    within = os.path.join(tmp, "within.jsonl")
    with open(within, "w") as f:
        f.write("[" + " " * ((1 << 20) - 2) + "]\n")
    rc, err, _ = merge([within])
    check(rc == 2 and "not a JSON line" in err and "longer" not in err and "NUL" not in err,
          f"a line of 1 MiB is read: {err.strip()}")

print(f"test_merge_limits: {'FAILED' if failures else 'passed'} ({failures} failed checks)")
sys.exit(1 if failures else 0)
