#!/bin/sh
# test_limits.sh -- what a run may spend, against scripts that would spend
# more: a plugin whose step runs cablab.run on a scenario listing itself
# (unbounded C recursion before), one whose init does the same, a plugin
# that takes most of a second per step (a 30 s run would take hours), a
# program whose failed inner runs hold Lua controllers, a run over its CPU
# limit.  Each must end within 5 s of CPU time with status 3 and a message
# that names the limit; the sanitizer build runs the same script and
# reports leaks.  CPU time, not wall time: the limits are CPU limits, and
# a machine running other jobs stretches the wall time of a run, not its
# CPU time.
#
# usage: test_limits.sh CABLAB
CABLAB=$1
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT INT TERM
FAILS=0

# expect NAME STATUS PATTERN -- ARGS...: cablab ARGS within 5 s of CPU
# time (user + sys, GNU time), exit STATUS, stderr matching PATTERN
# (grep -E).  The kill after 60 s of wall time is only a backstop for a
# run that never ends.
expect() {
    name=$1 want=$2 pattern=$3
    shift 4
    /usr/bin/time -f "%U %S" -o "$TMP/cpu" timeout -s KILL 60 "$CABLAB" "$@" >"$TMP/out" 2>"$TMP/err"
    rc=$?
    took=$(tail -n 1 "$TMP/cpu" | awk '{ printf "%.2f", $1 + $2 }')
    if [ "$rc" -ne "$want" ]; then
        echo "FAIL: $name: exit $rc, want $want: $(head -c 400 "$TMP/err")"; FAILS=$((FAILS + 1))
    elif awk -v t="$took" 'BEGIN { exit !(t > 5) }'; then
        echo "FAIL: $name: took $took s of CPU"; FAILS=$((FAILS + 1))
    elif ! grep -Eq -- "$pattern" "$TMP/err"; then
        echo "FAIL: $name: stderr lacks /$pattern/: $(head -c 400 "$TMP/err")"; FAILS=$((FAILS + 1))
    elif grep -q "LeakSanitizer\|AddressSanitizer\|runtime error" "$TMP/err"; then
        echo "FAIL: $name: sanitizer report: $(head -c 400 "$TMP/err")"; FAILS=$((FAILS + 1))
    else
        echo "ok: $name: exit $rc in $took s of CPU: $(grep -E -- "$pattern" "$TMP/err" | head -1 | cut -c1-160)"
    fi
}

cat > "$TMP/rec.lua" <<'LUA'
return cablab.controller { step = function(self, s)
  cablab.run(cablab.scenario { duration = 2, controllers = { "rec.lua" } })
  return 0, 0, 0, 0 end }
LUA
cat > "$TMP/rec_run.lua" <<'LUA'
return cablab.scenario { duration = 2, controllers = { "passive", "rec.lua" } }
LUA
expect "cablab.run inside a step" 3 "rec: .*cablab.run: not inside a controller's step" -- run "$TMP/rec_run.lua"
expect "the same under --json: a fault in the JSON" 3 "not inside a controller's step" -- run "$TMP/rec_run.lua" --json
grep -q '"fallback":true' "$TMP/out" && grep -q '"faults":\[{' "$TMP/out" ||
    { echo "FAIL: the JSON shows no fault: $(head -c 300 "$TMP/out")"; FAILS=$((FAILS + 1)); }

cat > "$TMP/reci.lua" <<'LUA'
return cablab.controller {
  init = function(self) cablab.run(cablab.scenario { duration = 2, controllers = { "reci.lua" } }) end,
  step = function() return 0, 0, 0, 0 end }
LUA
cat > "$TMP/reci_run.lua" <<'LUA'
return cablab.scenario { duration = 2, controllers = { "passive", "reci.lua" } }
LUA
expect "cablab.run recursing through init" 3 "nested 3 deep" -- run "$TMP/reci_run.lua"

cat > "$TMP/slow.lua" <<'LUA'
return cablab.controller { step = function(self, s)
  local t = os.clock() while os.clock() - t < 0.8 do end
  return 0, 0, 0, 0 end }
LUA
cat > "$TMP/slow_run.lua" <<'LUA'
return cablab.scenario { duration = 30, controllers = { "passive", "slow.lua" } }
LUA
expect "a plugin at 0.8 s per step" 3 "slow: took .* ms per step on average, over the limit of 100 ms" -- \
    run "$TMP/slow_run.lua" --budget 1e12

cat > "$TMP/hold.lua" <<'LUA'
return cablab.controller { init = function(self) self.big = string.rep("x", 1e6) end,
  step = function() return 0, 0, 0, 0 end }
LUA
cat > "$TMP/leak.lua" <<'LUA'
for i = 1, 20 do
  pcall(cablab.run, cablab.scenario { duration = 0.5, settle = 0, controllers = { "hold.lua", "nonexistent.lua" } })
end
cablab.run(cablab.scenario { duration = 0.5, settle = 0, controllers = { "hold.lua", "nonexistent.lua" } })
LUA
expect "failed inner runs holding Lua controllers" 2 "nonexistent.lua not found" -- run "$TMP/leak.lua"

cat > "$TMP/long.lua" <<'LUA'
return cablab.scenario { duration = 3600, controllers = { "passive", "pid", "fuzzy_pid" } }
LUA
expect "a run over its CPU limit" 3 "CPU time limit of 1 s is used up" -- run "$TMP/long.lua" --max-cpu 1

# A program's cablab.run is charged to the run's limits (--max-sim,
# --max-cpu), not to the 2 s clock of the program's own Lua call: sixteen
# runs that take longer than that together must end normally.  The CPU
# time shows that the wall time did pass the call's 2 s.
cat > "$TMP/many.lua" <<'LUA'
for i = 1, 16 do
  cablab.run { duration = 30, settle = 0, road = { kind = "iso8608", class = "A", speed = 10, seed = i },
               controllers = { "passive", "mpc" } }
end
LUA
/usr/bin/time -f "%U %S" -o "$TMP/cpu" timeout -s KILL 300 "$CABLAB" run "$TMP/many.lua" >"$TMP/out" 2>"$TMP/err"
rc=$?
took=$(tail -n 1 "$TMP/cpu" | awk '{ printf "%.2f", $1 + $2 }')
if [ "$rc" -ne 0 ]; then
    echo "FAIL: a program's long runs: exit $rc: $(head -c 400 "$TMP/err")"; FAILS=$((FAILS + 1))
elif awk -v t="$took" 'BEGIN { exit !(t < 2.1) }'; then
    echo "FAIL: a program's long runs took only $took s of CPU: raise their count to show the clock"; FAILS=$((FAILS + 1))
else
    echo "ok: a program's runs took $took s of CPU, past the 2 s of its Lua call, and it ended normally"
fi

# On a terminal, neither a script's print nor its error message may pass an
# escape sequence through (script(1) gives the run a pseudo-terminal).
printf 'print("a\\27[31mred")\nerror("x\\27[2Jy")\n' > "$TMP/esc.lua"
if command -v script >/dev/null; then
    script -qc "$CABLAB run $TMP/esc.lua" /dev/null > "$TMP/tty" 2>&1
    if grep -q "$(printf '\033')" "$TMP/tty"; then
        echo "FAIL: an escape sequence reached the terminal: $(cat -v "$TMP/tty")"; FAILS=$((FAILS + 1))
    elif grep -q 'a\\27\[31mred' "$TMP/tty" && grep -q 'x\\27\[2Jy' "$TMP/tty"; then
        echo "ok: print and error text reach a terminal escaped: $(tr -d '\r' < "$TMP/tty" | tr '\n' ' ')"
    else
        echo "FAIL: unexpected terminal output: $(cat -v "$TMP/tty")"; FAILS=$((FAILS + 1))
    fi
fi

[ "$FAILS" -eq 0 ] && echo "test_limits: passed" || echo "test_limits: $FAILS failed"
[ "$FAILS" -eq 0 ]
