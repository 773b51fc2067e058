#!/bin/sh
# test_tui_replay.sh -- a plugin that takes the TUI's simulation child
# with it, and what the child says on its stderr.
#
# A step that hangs in C once t passes 2 s (string comparisons no
# instruction budget sees), beside passive and skyhook lanes: the
# supervisor kills the child, and without any key a fresh one replays the
# run to there with that controller failing, so its lane shows the fault
# (passive from t = 2.00x s, "!" in the table) and the run goes on: the
# simulated time passes the crash, the figures move, and paused, every
# lane's figures are those of `cablab run` of the same length (which
# tries again with the lane passive from the same step); the keys work
# again.  r clears the doom: a fresh child from t = 0 runs the plugin
# again; a road key then, before the hang, is replayed at its time.
#
# Then a trusted plugin that floods its stderr (5000 lines), writes three
# more (an escape sequence and a NUL among them) and exits: the status
# line gives its newest line, nothing is replayed (it was not killed), and
# after q the real stderr has the last 4 KiB of it, the lines dropped
# before counted exactly, each line escaped and marked as the child's.
#
# usage: test_tui_replay.sh SOURCE_ROOT COMMAND...   (as test_tui.sh)

. "$(dirname "$0")/tui_lib.sh"   # reads SOURCE_ROOT COMMAND... from the arguments

seccomp() { awk '/^Seccomp:/ { print $2 }' "/proc/$1/status" 2>/dev/null; }
one() { [ -n "$1" ] && [ "$(echo "$1" | grep -c .)" -eq 1 ]; }
heave_row() { screen | grep '^ heave'; }
no_alert() { screen | head -1 | grep -q '^ cablab  crash.lua'; }
near() { awk -v a="$1" -v b="$2" 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(b > 0 && d <= 0.01 * b) }'; }

mkdir -p "$TMP/plugins"
cp "$SRC/plugins/skyhook.lua" "$TMP/plugins/"
cat > "$TMP/late.lua" <<'LUA'
-- hangs in C once t passes 2 s: 16 MiB string comparisons between two
-- ticks of the hook (tests/hostile/plugins/step_attack.lua, strcmp)
return cablab.controller {
  name = "late",
  step = function(self, s)
    if s.t > 2 then
      local x = ("\0"):rep(2^24)
      while true do local _ = x < x or x < x or x < x or x < x end
    end
    local u = -4000 * s.cab_vel.heave     -- a figure of its own until then
    return u, u, u, u
  end,
}
LUA
scenario_on_a crash.lua passive late.lua plugins/skyhook.lua
fault='fault: late: \./late\.lua: killed: still running 1\.0 s past the time limit of its call \(its process was ended\); passive from t = 2\.00[0-9] s'

start_tui 200 40 crash.lua
need "starts" wait_for "cab roll acceleration" 10
first=$(sim_pids)
need "one simulation child ($first)" one "$first"
check "the hang is seen" wait_for "simulation not responding: lane 2 late, step" 10
need "replayed without the plugin: the lane's fault, passive from the crash" wait_for "$fault" 30
check "the table marks the lane" wait_for "2 late !" 2
second=$(sim_pids)
check "a fresh child ($second, the first $first)" [ "$second" != "$first" ]
check "one child, contained (seccomp mode $(seccomp "$second"))" [ "$(seccomp "$second")" = 2 ]
check "no key was needed: the status line is the run's, no death" until_true 10 no_alert
check "the simulated time goes on past the crash" until_t 3 30
row=$(heave_row)
t1=$(sim_t)
check "and further" until_t "$(awk -v t="${t1:-0}" 'BEGIN { print t + 1 }')" 30
check "the figures move on (was: $row)" [ "$(heave_row)" != "$row" ]
need "paused" pause
t=$(sim_t)
screen > "$TMP/screen"
need "paused at a time ($t)" [ -n "$t" ]
${TUI% tui} run "$TMP/crash.lua" --set duration="$t" > "$TMP/headless" 2>/dev/null
for row in heave pitch; do
    for col in 1 2 3; do
        tui=$(grep -E "^ *$row " "$TMP/screen" | head -1 | tr ' ' '\n' | grep -E '^[0-9]+\.[0-9]+$' | sed -n "${col}p")
        ref=$(grep -E "^$row rms" "$TMP/headless" | tr ' ' '\n' | grep -E '^[0-9]+\.[0-9]+$' | sed -n "${col}p")
        check "$row RMS of lane $col at t = $t s: TUI $tui, cablab run $ref (1 %)" near "$tui" "$ref"
    done
done
keys Space ']'
check "the keys work again (] to 11 m/s)" wait_for "road A  11\.0 m/s" 5
check "the lane is still marked" wait_for "2 late !" 1
keys r
check "r: the dooms are cleared" wait_gone "2 late !" 10
check "r: back from t = 0" wait_for " t 0\.[0-9]+ s " 10
keys Space c
check "r: a key changes the road (class B)" wait_for "road B  11\.0 m/s" 5
t0=$(sim_t)
need "and that before the hang (t = $t0 s)" less "${t0:-9}" 2
from=$(screen | grep -o 'RMS from t=[0-9.]* s')
keys Space
check "r: the plugin runs past 2 s again, and hangs" wait_for "simulation not responding: lane 2 late, step" 15
check "r: it is replayed again" wait_for "$fault" 40
check "the replay applied the key at its time: the road is still B" wait_for "road B  11\.0 m/s" 5
check "with the figures counting from the key, as before (${from:-no header})" wait_for "${from:-no header}" 2
keys q
check "q exits with status 0" [ "$(wait_exit 5)" = "EXIT=0" ]

# What the child writes to its stderr, with --trust so that a plugin can.
cat > "$TMP/bye.lua" <<'LUA'
return cablab.controller {
  name = "bye",
  step = function(self, s)
    if s.t > 1 then
      io.stderr:write(("flood\n"):rep(5000))
      io.stderr:write("bye: first line\n\27[31mred\0nul\n")
      io.stderr:write("bye: the plugin leaves at t > 1 s\n")
      os.exit(7)
    end
    return 0, 0, 0, 0
  end,
}
LUA
scenario_on_a exit.lua passive bye.lua
start_tui 100 40 --trust exit.lua "2>stderr.txt"
need "stderr: starts" wait_for "cab roll acceleration" 10
check "stderr: the status line gives the child's newest line" \
    wait_for "^ simulation child exited with status 7 at t=[0-9.]+ s; stderr: bye: the plugin leaves at t > 1 s" 15
sleep 1
check "stderr: an exit is not replayed" wait_for "^ simulation child exited" 1
keys q
check "stderr: q exits with status 0" [ "$(wait_exit 5)" = "EXIT=0" ]
err=$TMP/stderr.txt
check "stderr: the real stderr has the child's lines, marked" \
    grep -q '^cablab tui: simulation child: bye: the plugin leaves at t > 1 s$' "$err"
check "stderr: escaped (the escape sequence, the NUL)" \
    grep -qF 'cablab tui: simulation child: \27[31mred\0nul' "$err"
check "stderr: no raw control byte" [ "$(tr -d '\n' < "$err" | tr -d '[:print:]' | wc -c)" -eq 0 ]
cat > "$TMP/last3" <<'EOF'
cablab tui: simulation child: bye: first line
cablab tui: simulation child: \27[31mred\0nul
cablab tui: simulation child: bye: the plugin leaves at t > 1 s
EOF
tail -3 "$err" > "$TMP/tail3"
check "stderr: the newest three lines last, in order" cmp -s "$TMP/last3" "$TMP/tail3"
dropped=$(sed -n 's/^cablab tui: simulation child: (\([0-9]*\) earlier lines dropped)$/\1/p' "$err")
kept=$(grep -c '^cablab tui: simulation child: flood$' "$err")
check "stderr: the flood bounded ($kept lines kept of 5000)" [ "$kept" -gt 0 -a "$kept" -lt 700 ]
check "stderr: the rest counted ($dropped dropped)" [ "$((${dropped:-0} + kept))" -eq 5000 ]

finish
