#!/bin/sh
# test_schema.sh -- one result, one set of names: the key paths of the
# result records in `cablab run --json`, in the tables cablab.run returns
# to Lua, and in the field tables of docs/cli.md are the same set; and the
# sensor view a Lua controller gets is the table of docs/controllers.md.
#
# The key paths of the `tune --json` and `psd --json` documents are the
# tables of their sections in docs/cli.md.
#
# usage: test_schema.sh CABLAB   (run from the source root)
CABLAB=$1
command -v python3 >/dev/null || { echo "SKIP: no python3 to read JSON"; exit 77; }
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT INT TERM

"$CABLAB" run tests/schema/keys.lua --json > "$TMP/run.json" 2>/dev/null
[ -s "$TMP/run.json" ] || { echo "FAIL: run --json wrote nothing"; exit 1; }
"$CABLAB" run tests/schema/keys_program.lua > "$TMP/lua.txt" 2>/dev/null
[ -s "$TMP/lua.txt" ] || { echo "FAIL: the Lua program printed nothing"; exit 1; }

"$CABLAB" tune scenarios/paper_class_a.lua --controller pid --set duration=2 --evaluations 3 --json \
    >"$TMP/tune.json" 2>/dev/null
[ -s "$TMP/tune.json" ] || { echo "FAIL: tune --json wrote nothing"; exit 1; }
"$CABLAB" psd scenarios/paper_class_a.lua --set duration=3 --set settle=0.5 --json >"$TMP/psd.json" 2>/dev/null
[ -s "$TMP/psd.json" ] || { echo "FAIL: psd --json wrote nothing"; exit 1; }

"$CABLAB" run tests/schema/sensors.lua 2>/dev/null | grep '^sensor ' > "$TMP/sensors.txt"
[ -s "$TMP/sensors.txt" ] || { echo "FAIL: the sensor plugin printed nothing"; exit 1; }

failed=0
python3 - "$TMP/run.json" "$TMP/lua.txt" docs/cli.md "$TMP/sensors.txt" docs/controllers.md <<'PY' || failed=1
import json, re, sys

def walk(v, prefix, out):
    """Key paths of v: objects by name, arrays as [], empty ones as themselves."""
    if isinstance(v, dict) and v:
        for k, x in v.items():
            walk(x, prefix + ("." if prefix else "") + k, out)
    elif isinstance(v, list) and v:
        for x in v:
            walk(x, prefix + "[]", out)
    elif prefix:
        out.add(prefix)

def leaves(paths):
    """Drops a path that another one extends (an empty faults list beside a full one)."""
    return {p for p in paths if not any(q != p and (q.startswith(p + ".") or q.startswith(p + "[]")) for q in paths)}

doc = json.load(open(sys.argv[1]))
run = set()
for record in doc["results"]:
    walk(record, "", run)
run = leaves(run)
lua = leaves({line.strip() for line in open(sys.argv[2]) if line.strip()})

# docs/cli.md: the first column of the tables under "### `results[i]`" and
# "### `qp`"; "`rms.heave`, `.pitch`" means rms.heave and rms.pitch.
docs, section = set(), None
for line in open(sys.argv[3], encoding="utf-8"):
    head = re.match(r"^#+ (.*)", line)
    if head:
        title = head.group(1)
        section = "" if title.startswith("`results[i]`") else "qp." if title.startswith("`qp`") else None
        continue
    if section is None or not line.startswith("| `"):
        continue
    names = re.findall(r"`([^`]+)`", line.split("|")[1])
    base = ""
    for n in names:
        if n.startswith("."):
            n = base + n
        else:
            base = n.rsplit(".", 1)[0] if "." in n else ""
        docs.add(section + n)
docs = leaves(docs)

ok = True
for name, got in (("run --json", run), ("cablab.run", lua), ("docs/cli.md", docs)):
    for other_name, other in (("run --json", run), ("cablab.run", lua), ("docs/cli.md", docs)):
        if other_name <= name:
            continue
        if got != other:
            ok = False
            print("FAIL: %s and %s differ" % (name, other_name))
            for p in sorted(got - other):
                print("  only in %s: %s" % (name, p))
            for p in sorted(other - got):
                print("  only in %s: %s" % (other_name, p))
if ok:
    print("ok: %d key paths, the same in run --json, cablab.run and docs/cli.md" % len(run))

# the sensor view: names and sizes as a plugin sees them, against the table
# under "## The sensor view" in docs/controllers.md
seen = {}
for line in open(sys.argv[4]):
    _, name, n = line.split()
    seen[name] = int(n)
documented, in_view = {}, False
for line in open(sys.argv[5], encoding="utf-8"):
    if line.startswith("## "):
        in_view = line.startswith("## The sensor view")
        continue
    m = re.match(r"^\| `(\w+)` \| ([^|]+) \|", line)
    if in_view and m:
        shape = m.group(2).strip()
        documented[m.group(1)] = 1 if shape == "number" else len(re.findall("`", shape)) // 2 or int(shape)
if seen != documented:
    ok = False
    print("FAIL: the sensor view %s, docs/controllers.md %s" % (sorted(seen.items()), sorted(documented.items())))
else:
    print("ok: %d sensor fields, the same for a plugin and in docs/controllers.md" % len(seen))
sys.exit(0 if ok else 1)
PY

# tune --json and psd --json against the tables of their sections
# ("#### The `CMD --json` document"): "`a.b`, `.c`" means a.b and a.c,
# "[i]" an array, AXIS each of heave, pitch and roll; tune's figure objects
# have a table of their own
python3 - "$TMP/tune.json" "$TMP/psd.json" docs/cli.md <<'PY' || failed=1
import json, re, sys

def walk(v, prefix, out):
    """Key paths of v: objects by name, an array as [] (of scalars: the array itself)."""
    if isinstance(v, dict):
        for k, x in v.items():
            walk(x, prefix + ("." if prefix else "") + k, out)
    elif isinstance(v, list) and v and isinstance(v[0], (dict, list)):
        for x in v:
            walk(x, prefix + "[]", out)
    else:
        out.add(prefix)

tables, heading = {}, None
for line in open(sys.argv[3], encoding="utf-8"):
    head = re.match(r"^#+ (.*)", line)
    if head:
        heading = head.group(1)
        continue
    if heading and " --json`" in heading and line.startswith("| `"):
        base = ""
        for n in re.findall(r"`([^`]+)`", line.split("|")[1]):
            if n.startswith("."):
                n = base + n
            else:
                base = n.rsplit(".", 1)[0] if "." in n else ""
            n = re.sub(r"\[[ik]\]", "[]", n)
            tables.setdefault(heading, []).extend(n.replace("AXIS", a) for a in ("heave", "pitch", "roll")
                                                  if "AXIS" in n or a == "heave")
top = tables.get("The `tune --json` document", [])
each = tables.get("`figures.GROUP.KEY` of `tune --json`", [])
tune = {n for n in top if not n.startswith("figures.")}
tune |= {n + "." + f for n in top if n.startswith("figures.") for f in each}
ok = True
for name, path, docs in (("tune", sys.argv[1], tune), ("psd", sys.argv[2], set(tables.get("The `psd --json` document", [])))):
    got = set()
    walk(json.load(open(path)), "", got)
    if got != docs or not docs:
        ok = False
        for p in sorted(got - docs):
            print("FAIL: %s --json has %s, docs/cli.md does not" % (name, p))
        for p in sorted(docs - got):
            print("FAIL: docs/cli.md has %s, %s --json does not" % (p, name))
    else:
        print("ok: %d key paths, the same in %s --json and docs/cli.md" % (len(got), name))
sys.exit(0 if ok else 1)
PY
exit $failed
