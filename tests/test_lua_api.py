#!/usr/bin/env python3
"""test_lua_api.py -- every example of docs/lua-api.md runs.

Each ```lua block is written to a file in a scratch directory and run
with `cablab run` there; it must exit 0.  A block whose first line is
`-- file: NAME.lua` is only saved under NAME.lua, for the blocks after it
(a controller and the scenario that uses it); one whose first line is
`-- args: ...` is run with those arguments after the file.  Every name of the
module (as the module itself lists them) must appear in an example.

And cablab.run is `cablab run`'s run: one scenario, with a plugin's
parameters and a lane that faults half-way, run by `cablab run --json` and
by a program calling cablab.run, gives the same figures to the last digit
JSON prints, and the same fault.  Usage: test_lua_api.py CABLAB (run from
the source root).
"""
import json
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

# The same scenario, as a file and inside a program: every figure of every
# lane the same, the faulted lane's fallback and message too.
SAME = """cablab.scenario { duration = 1, settle = 0.1,
  controllers = { "passive", "skyhook.lua", "nan_at_5s.lua" },
  skyhook = { c_sky = 5000 }, nan_at_5s = { t_fail = 0.4 } }"""
PROGRAM = """local r = cablab.run(%s)
local function walk(prefix, t)
  local keys = {}
  for k in pairs(t) do keys[#keys + 1] = k end
  table.sort(keys)
  for _, k in ipairs(keys) do
    local v = t[k]
    if type(v) == "table" then walk(prefix .. k .. ".", v)
    elseif type(v) == "number" then print(prefix .. k .. " " .. string.format("%%.10g", v))
    else print(prefix .. k .. " " .. tostring(v)) end
  end
end
for i, lane in ipairs(r) do walk(lane.controller .. ".", lane) end
""" % SAME


def flatten(prefix, v, out):
    if isinstance(v, dict):
        for k in v:
            flatten(prefix + k + ".", v[k], out)
    elif isinstance(v, list):
        for i, x in enumerate(v, 1):
            flatten(prefix + str(i) + ".", x, out)
    elif isinstance(v, bool):
        out[prefix[:-1]] = "true" if v else "false"
    elif isinstance(v, (int, float)):
        out[prefix[:-1]] = "%.10g" % v
    else:
        out[prefix[:-1]] = str(v)
    return out


# step_time_us is the one figure that is measured, not computed
MEASURED = ".step_time_us."
with tempfile.TemporaryDirectory() as tmp:
    open(os.path.join(tmp, "same.lua"), "w").write("return " + SAME + "\n")
    open(os.path.join(tmp, "same_program.lua"), "w").write(PROGRAM)
    cli = subprocess.run([CABLAB, "run", "same.lua", "--json"], capture_output=True, text=True, cwd=tmp)
    prog = subprocess.run([CABLAB, "run", "same_program.lua"], capture_output=True, text=True, cwd=tmp)
try:
    doc = json.loads(cli.stdout)
except ValueError:
    doc = {"results": []}
want = {}
for lane in doc["results"]:
    flatten(lane["controller"] + ".", lane, want)
got = dict(l.split(" ", 1) for l in prog.stdout.splitlines() if " " in l)
check(prog.returncode == 0 and len(doc["results"]) == 3,
      "the scenario runs as a file (exit %d, %d lanes) and in a program (exit %d) %s" %
      (cli.returncode, len(doc["results"]), prog.returncode, prog.stderr[-300:]))
compared = [k for k in want if MEASURED not in "." + k]
differ = [k for k in compared if got.get(k) != want[k]]
check(len(compared) > 100 and not differ, "cablab.run and run --json agree on %d figures%s" %
      (len(compared), "" if not differ else ": " + "; ".join("%s %s vs %s" % (k, got.get(k), want[k])
                                                              for k in differ[:5])))
check(want.get("nan_at_5s.fallback") == "true" and "t = 0.400" in want.get("nan_at_5s.faults.1.message", ""),
      "the faulted lane is among them: %s" % want.get("nan_at_5s.faults.1.message"))

# A plugin's bad parameter two runs deep: the message names each place once
# (the program's scenario, the inner scenario's bad field), not the inner
# scenario table's line on top of its field's.
NESTED = {
    "badp.lua": 'return cablab.controller { name = "badp", params = { g = 1 },\n'
                '  step = function(self, s, dt) return { 0, 0, 0, 0 } end }\n',
    "outer.lua": 'return cablab.controller { name = "outer", init = function(self)\n'
                 '  local s = cablab.scenario { duration = 0.05, settle = 0, controllers = { "badp.lua" },\n'
                 '    badp = { h = 2 } }\n'
                 '  cablab.run(s) end,\n'
                 '  step = function(self, s, dt) return { 0, 0, 0, 0 } end }\n',
    "nested.lua": 'local s = cablab.scenario { duration = 0.1, settle = 0, controllers = { "outer.lua" } }\n'
                  'cablab.run(s)\n'
                  'return cablab.scenario { duration = 0.02, settle = 0 }\n',
}
with tempfile.TemporaryDirectory() as tmp:
    for name, text in NESTED.items():
        open(os.path.join(tmp, name), "w").write(text)
    r = subprocess.run([CABLAB, "run", "nested.lua"], capture_output=True, text=True, cwd=tmp)
places = re.findall(r"[\w./]+\.lua:\d+:", r.stderr)
check(r.returncode == 2 and "unknown parameter" in r.stderr and places == ["nested.lua:1:", "./outer.lua:3:"],
      "a nested run's error names each place once (exit %d): %s" % (r.returncode, r.stderr.strip()))

print("test_lua_api: %s (%d failed checks)" % ("passed" if not failed else "FAILED", failed))
sys.exit(1 if failed else 0)
