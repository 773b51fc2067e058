#!/usr/bin/env python3
"""test_lua_api.py -- every example of docs/lua-api.md runs.

Each ```lua block is written to a file in a scratch directory and run
with `cablab run` there; it must exit 0.  A block whose first line is
`-- file: NAME.lua` is only saved under NAME.lua, for the blocks after it
(a controller and the scenario that uses it); one whose first line is
`-- args: ...` is run with those arguments after the file.  Every name of the
module (as the module itself lists them) must appear in an example.  Usage: test_lua_api.py CABLAB (run from
the source root).
"""
import os
import re
import subprocess
import sys
import tempfile

CABLAB = os.path.abspath(sys.argv[1])
# What the module holds, asked of the module itself: a program that prints
# the names of the cablab table (and then runs a 20-step scenario, since a
# file must be one or run one).
LIST = """local t = {}
for k in pairs(cablab) do t[#t + 1] = k end
table.sort(t)
print("cablab: " .. table.concat(t, " "))
return cablab.scenario { duration = 0.02, settle = 0 }
"""
with tempfile.TemporaryDirectory() as tmp:
    open(os.path.join(tmp, "list.lua"), "w").write(LIST)
    r = subprocess.run([CABLAB, "run", "list.lua"], capture_output=True, text=True, cwd=tmp)
listed = [l for l in r.stdout.splitlines() if l.startswith("cablab: ")]
FUNCTIONS = listed[0].split()[1:] if listed else []
failed = 0


def check(ok, what):
    global failed
    print(("ok   " if ok else "FAIL ") + what)
    failed += not ok


check(r.returncode == 0 and len(FUNCTIONS) >= 10, "the module lists %d names: %s %s" %
      (len(FUNCTIONS), " ".join(FUNCTIONS), r.stderr[-300:]))
doc = open("docs/lua-api.md").read()
blocks = re.findall(r"```lua\n(.*?)```", doc, re.S)
check(len(blocks) >= len(FUNCTIONS), "%d examples" % len(blocks))
code = "\n".join(blocks)
for f in FUNCTIONS:
    check(("cablab." + f) in code, "an example uses cablab.%s" % f)
with tempfile.TemporaryDirectory() as tmp:
    for i, b in enumerate(blocks, 1):
        m = re.match(r"-- file: (\S+\.lua)\n", b)
        if m:
            open(os.path.join(tmp, m.group(1)), "w").write(b)
            continue
        path = os.path.join(tmp, "example%d.lua" % i)
        open(path, "w").write(b)
        m = re.match(r"-- args: (.*)\n", b)
        args = m.group(1).split() if m else []
        r = subprocess.run([CABLAB, "run", path] + args, capture_output=True, text=True, cwd=tmp)
        first = b.strip().splitlines()[0][:60]
        check(r.returncode == 0, "example %d (%s) exits %d %s" % (i, first, r.returncode, r.stderr[-400:]))

print("test_lua_api: %s (%d failed checks)" % ("passed" if not failed else "FAILED", failed))
sys.exit(1 if failed else 0)
