#!/usr/bin/env bash
# test_sweep.sh -- grids of variants (docs/batch.md): a 2x2x2 sweep gives
# the same merged table, byte for byte, serially, with -j 2 and as three
# shards merged; merge refuses a missing or a doubled shard and names the
# variants; bad input exits 2 with one line on stderr and nothing on
# stdout; --jsonl alone is one line holding the run --json document.
#
#   test_sweep.sh CABLAB             the above
#   test_sweep.sh CABLAB parallel    the GNU parallel command of
#                                    docs/batch.md matches -j (77: no parallel)
#   test_sweep.sh CABLAB speed       -j 2 takes at most 0.6x the serial time
#                                    of a 16-run sweep (77: fewer than 2 cores)
# Run from the source root, where scenarios/ is.
set -u
. "$(dirname "$0")/shlib.sh" "$@"
mode=${2:-}

# The study: 2 speeds x 2 horizons x 2 seeds of a short class A road.
study=(scenarios/paper_class_a.lua --set duration=2 --set controllers=passive,mpc,plugins/skyhook.lua
       --sweep road.speed=5,10 --sweep mpc.horizon=10:20:10 --seeds 2)

# same A B WHAT: files A and B are equal
same() { cmp -s "$1" "$2" && echo "ok  $3" || fail "$3: $(diff "$1" "$2" | head -5)"; }

# merged NAME FILES...: the table, JSON and CSV of merge, in NAME.{txt,json,csv}
merged() {
    local name=$1
    shift
    "$cablab" merge "$@" >"$tmp/$name.txt" || fail "merge $*: exit $?"
    "$cablab" merge "$@" --json >"$tmp/$name.json" || fail "merge --json $*: exit $?"
    "$cablab" merge "$@" --csv >"$tmp/$name.csv" || fail "merge --csv $*: exit $?"
}

if [ "$mode" = parallel ]; then
    command -v parallel >/dev/null || { echo "skip: GNU parallel is not installed"; exit 77; }
    "$cablab" run "${study[@]}" -j 2 --jsonl >"$tmp/all.jsonl" || fail "run -j 2: exit $?"
    # docs/batch.md, "GNU parallel on one machine", with 3 shards
    parallel --will-cite --halt now,fail=1 "$cablab" run scenarios/paper_class_a.lua --set duration=2 \
        --set controllers=passive,mpc,plugins/skyhook.lua --sweep road.speed=5,10 --sweep mpc.horizon=10:20:10 \
        --seeds 2 --shard {}/3 -j 1 --jsonl '>' "$tmp"/shard-{}.jsonl ::: 1 2 3 || fail "parallel: exit $?"
    merged j2 "$tmp/all.jsonl"
    merged par "$tmp"/shard-3.jsonl "$tmp"/shard-1.jsonl "$tmp"/shard-2.jsonl
    for ext in txt json csv; do same "$tmp/j2.$ext" "$tmp/par.$ext" "GNU parallel, 3 shards = -j 2 ($ext)"; done
    finish
fi

if [ "$mode" = speed ]; then
    [ "$(nproc)" -ge 2 ] || { echo "skip: fewer than 2 cores"; exit 77; }
    sixteen=(scenarios/paper_class_a.lua --set duration=4 --sweep road.speed=5,10,15,20 --seeds 4 --jsonl)
    # the fastest of five runs each, alternating, so that a burst of other
    # load on a shared machine does not decide it.  Two free cores are what
    # is measured: when even the serial run never had a whole core, or -j 2
    # ran two processes at once but never got two cores, other jobs held
    # them and the speed-up cannot be told (77); -j 2 that never ran two at
    # once is a failure.
    python3 - "$cablab" "${sixteen[@]}" <<'EOF'
import resource, subprocess, sys, time
FULL_CORE = 0.85    # of a core: less, and another process had the rest
TWO_AT_ONCE = 1.2   # cores: more, and -j 2 did run two processes at once
TWO_FREE = 1.7      # cores: what two runs get on two free cores
best, cores = {1: 1e9, 2: 1e9}, {1: 0.0, 2: 0.0}
for _ in range(5):
    for j in (1, 2):
        r0, t0 = resource.getrusage(resource.RUSAGE_CHILDREN), time.monotonic()
        subprocess.run([sys.argv[1], "run"] + sys.argv[2:] + ["-j", str(j)], check=True, stdout=subprocess.DEVNULL)
        wall, r1 = time.monotonic() - t0, resource.getrusage(resource.RUSAGE_CHILDREN)
        cpu = r1.ru_utime - r0.ru_utime + r1.ru_stime - r0.ru_stime
        best[j], cores[j] = min(best[j], wall), max(cores[j], cpu / wall)
ratio = best[2] / best[1]
print(f"16 runs: serial {best[1]:.2f} s ({cores[1]:.2f} cores), -j 2 {best[2]:.2f} s ({cores[2]:.2f} cores), "
      f"ratio {ratio:.3f}")
if ratio <= 0.6:
    print("ok  -j 2 at most 0.6x serial")
    sys.exit(0)
if cores[1] < FULL_CORE:
    print("skip: the machine is busy, the serial run never had a whole core")
    sys.exit(77)
if cores[2] < TWO_AT_ONCE:
    print("FAIL: -j 2 never ran two processes at once")
    sys.exit(1)
if cores[2] < TWO_FREE:
    print("skip: the machine is busy, -j 2 never had two whole cores")
    sys.exit(77)
print("FAIL: -j 2 had two cores and still took more than 0.6x serial")
sys.exit(1)
EOF
    exit $?
fi

# ---- the same table serially, with -j 2 and as 3 shards --------------------
"$cablab" run "${study[@]}" -j 1 --jsonl >"$tmp/serial.jsonl" || fail "run -j 1: exit $?"
"$cablab" run "${study[@]}" -j 2 --jsonl >"$tmp/j2.jsonl" || fail "run -j 2: exit $?"
for k in 1 2 3; do
    "$cablab" run "${study[@]}" --shard $k/3 --jsonl >"$tmp/shard-$k.jsonl" || fail "run --shard $k/3: exit $?"
done
[ "$(wc -l <"$tmp/serial.jsonl")" -eq 8 ] && echo "ok  8 lines" || fail "serial: $(wc -l <"$tmp/serial.jsonl") lines, want 8"
[ "$(cat "$tmp"/shard-*.jsonl | wc -l)" -eq 8 ] && echo "ok  3 shards hold 8 lines" || fail "shards: not 8 lines"
merged serial "$tmp/serial.jsonl"
merged j2 "$tmp/j2.jsonl"
merged shards "$tmp/shard-2.jsonl" "$tmp/shard-3.jsonl" "$tmp/shard-1.jsonl"
for ext in txt json csv; do
    same "$tmp/serial.$ext" "$tmp/j2.$ext" "-j 2 = serial ($ext)"
    same "$tmp/serial.$ext" "$tmp/shards.$ext" "3 shards merged = serial ($ext)"
done
# the lines themselves, but for the wall-clock timings
strip() { sed -E 's/"(step_time_us|qp)":\{[^}]*\}//g' "$1"; }
strip "$tmp/serial.jsonl" >"$tmp/a"
strip "$tmp/j2.jsonl" >"$tmp/b"
same "$tmp/a" "$tmp/b" "-j 2 lines = serial lines but for timings"
python3 - "$tmp/serial.json" <<'EOF' && echo "ok  merge --json: 4 points of 2 seeds, intervals" || fail "merge --json"
import json, sys
d = json.load(open(sys.argv[1]))
assert len(d["points"]) == 4, d["points"]
p = d["points"][0]
assert p["seeds"] == 2 and p["settings"] == {"road.speed": "5", "mpc.horizon": "10"}, p
c = {x["controller"]: x for x in p["controllers"]}
assert c["mpc"]["rms"]["heave"]["n"] == 2 and c["mpc"]["rms"]["heave"]["ci95"] > 0
assert c["mpc"]["reduction_pct"]["heave"]["mean"] > 0
assert [(q["a"], q["b"]) for q in p["paired"]] == [("mpc", "skyhook")]
EOF
# the table: 100 columns at most, a paired block per point, every row its unit
python3 - "$tmp/serial.txt" <<'EOF' && echo "ok  merge's table: 100 columns, 4 paired blocks, units" || fail "merge's table"
import re, sys
lines = open(sys.argv[1], encoding="utf-8").read().splitlines()
assert max(len(l) for l in lines) <= 100, max(lines, key=len)
assert sum(l.startswith("paired on the same 2 seeds") for l in lines) == 4
rows = [l for l in lines if "±" in l and not l.startswith(("4", "8"))]
assert rows and all(re.match(r"\S.{0,18}\s(m|rad)/s\^[0-9.]+\s", l) for l in rows), rows
assert not any(re.search(r"±0\.0+(?![0-9])", l) for l in rows), rows
EOF

# ---- merge refuses what is not the whole grid ------------------------------
# shard 2 of 3 holds variants 1, 4 and 7: v = ((speed * 2) + horizon) * 2 + seed
expect 2 "3 of 8 variants are missing: road.speed=5 mpc.horizon=10 road.seed=2; road.speed=10 mpc.horizon=10 road.seed=1; road.speed=10 mpc.horizon=20 road.seed=2" -- \
    merge "$tmp/shard-1.jsonl" "$tmp/shard-3.jsonl"
expect 2 "3 of 8 variants appear more than once: road.speed=5 mpc.horizon=10 road.seed=2 (" -- \
    merge "$tmp/shard-1.jsonl" "$tmp/shard-2.jsonl" "$tmp/shard-3.jsonl" "$tmp/shard-2.jsonl"
"$cablab" run scenarios/paper_class_a.lua --set duration=2 --sweep road.speed=5,10 --jsonl >"$tmp/other.jsonl"
expect 2 "is from another grid" -- merge "$tmp/serial.jsonl" "$tmp/other.jsonl"
echo 'not json' >"$tmp/junk.jsonl"
expect 2 "junk.jsonl:1: not a JSON line" -- merge "$tmp/junk.jsonl"
expect 2 "nope.jsonl: cannot open" -- merge "$tmp/nope.jsonl"

# ---- bad input to run ------------------------------------------------------
s=scenarios/paper_class_a.lua
expect 2 "--sweep road.nope: unknown setting" -- run $s --sweep road.nope=1,2 --jsonl
expect 2 "--sweep road.speed: -3 is out of range" -- run $s --sweep road.speed=10,-3 --jsonl
expect 2 "road.speed: empty list" -- run $s --sweep road.speed= --jsonl
expect 2 "road.speed: empty value in the list" -- run $s --sweep road.speed=5,,10 --jsonl
expect 2 "road.speed: the step" -- run $s --sweep road.speed=10:5:1 --jsonl
expect 2 "road.speed: \"x\" is not a number" -- run $s --sweep road.speed=1:x:1 --jsonl
expect 2 "road.speed: a range is start:stop[:step]" -- run $s --sweep road.speed=5::10 --jsonl
expect 2 "road.speed: a log range needs a whole n" -- run $s --sweep road.speed=log:5:10:2.5 --jsonl
expect 2 "road.speed: swept twice" -- run $s --sweep road.speed=5 --sweep road.speed=6 --jsonl
expect 2 "--shard 0/3: K must be 1 to N" -- run $s --shard 0/3 --jsonl
expect 2 "--shard 4/3: K must be 1 to N" -- run $s --shard 4/3 --jsonl
expect 2 "--shard \"2\": want K/N" -- run $s --shard 2 --jsonl
expect 2 "add --jsonl" -- run $s --sweep road.speed=5,10
expect 2 "--seeds and --sweep road.seed" -- run $s --seeds 3 --sweep road.seed=1,2 --jsonl
expect 2 "-j: 0 is out of range" -- run $s -j 0 --jsonl
printf 'cablab.run(cablab.scenario { duration = 1.5, controllers = { "passive" } })\n' >"$tmp/prog.lua"
expect 2 "is a program, not a scenario table" -- run "$tmp/prog.lua" --jsonl

# ---- --jsonl alone: one line, the run --json document inside ---------------
"$cablab" run $s --set duration=2 --jsonl >"$tmp/one.jsonl" || fail "run --jsonl: exit $?"
"$cablab" run $s --set duration=2 --json >"$tmp/one.json" || fail "run --json: exit $?"
python3 - "$tmp/one.jsonl" "$tmp/one.json" <<'EOF' && echo "ok  --jsonl alone: one line, the --json document" || fail "--jsonl alone"
import json, sys
lines = open(sys.argv[1]).read().splitlines()
assert len(lines) == 1
line, doc = json.loads(lines[0]), json.load(open(sys.argv[2]))
assert line["status"] == 0 and line["variant"] == {"index": 0, "point": 0, "settings": {}}
def drop(d):   # the wall-clock timings differ between any two runs
    for r in d["results"]:
        r.pop("step_time_us"); r.pop("qp", None)
    return d
assert drop(line["run"]) == drop(doc)
EOF
# a variant that fails when it runs (settle is not below duration) is a line
# with its status and error; merge leaves it out, names it, and exits 1
"$cablab" run $s --set controllers=passive --sweep duration=0.5,2 --jsonl -j 2 >"$tmp/failed.jsonl" 2>/dev/null
rc=$?
[ $rc -eq 2 ] && echo "ok  a sweep with a failed run exits 2" || fail "a sweep with a failed run: exit $rc, want 2"
grep -q '"status":2,"error":"settle: 1 s leaves nothing to measure' "$tmp/failed.jsonl" &&
    echo "ok  the failed variant's line says why" || fail "failed line: $(head -c 300 "$tmp/failed.jsonl")"
"$cablab" merge "$tmp/failed.jsonl" >"$tmp/out" 2>"$tmp/err"
rc=$?
[ $rc -eq 1 ] && grep -q "left out duration=0.5" "$tmp/err" && grep -q "^duration=2" "$tmp/out" &&
    echo "ok  merge leaves the failed run out, names it, exits 1" || fail "merge of a failed run: exit $rc, $(cat "$tmp/err")"

# what a trusted scenario writes on stdout goes to stderr: stdout is the lines
printf 'io.write("noise\\n")\nreturn cablab.scenario { duration = 2, controllers = { "passive" } }\n' >"$tmp/noisy.lua"
"$cablab" run "$tmp/noisy.lua" --trust --sweep road.speed=5,10 --jsonl -j 2 >"$tmp/out" 2>"$tmp/err"
[ "$(grep -c '^{"grid"' "$tmp/out")" = 2 ] && [ "$(wc -l <"$tmp/out")" = 2 ] && grep -q noise "$tmp/err" &&
    echo "ok  a script's io.write goes to stderr, stdout holds the 2 lines" || fail "noisy script: $(head -c 200 "$tmp/out")"

# road.seed=1:3 steps by 1, as --seeds 3 does
"$cablab" run $s --set duration=2 --set controllers=passive --sweep road.seed=1:3 --jsonl -j 2 >"$tmp/seeds.jsonl"
"$cablab" run $s --set duration=2 --set controllers=passive --seeds 3 --jsonl -j 2 >"$tmp/seeds3.jsonl"
"$cablab" merge "$tmp/seeds.jsonl" >"$tmp/a"
"$cablab" merge "$tmp/seeds3.jsonl" >"$tmp/b"
same "$tmp/a" "$tmp/b" "road.seed=1:3 = --seeds 3"
# a log range: 3 values from 5 to 20
"$cablab" run $s --set duration=2 --set controllers=passive --sweep road.speed=log:5:20:3 --jsonl -j 2 >"$tmp/log.jsonl"
python3 - "$tmp/log.jsonl" <<'EOF' && echo "ok  log:5:20:3 is 5, 10, 20" || fail "log range"
import json, sys
speeds = [json.loads(l)["run"]["scenario"]["road"]["speed"] for l in open(sys.argv[1])]
assert speeds == [5, 10, 20], speeds
EOF
finish
