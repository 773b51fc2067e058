#!/bin/sh
# test_tui_kill.sh -- the TUI's simulation child dies and the screen
# stays: killed from outside with SIGKILL mid-session, the status line
# says so with the simulated time, the keys still answer (the help opens
# and closes), r starts a fresh child whose simulated time moves again,
# and q exits with 0.  The controllers there are built-in ones: a kill
# that lands inside a Lua plugin's step is replayed without that plugin
# (tests/test_tui_replay.sh), one outside any step is what this checks.
# Then a step that hangs in C from the first step on, where no
# instruction budget reaches: the supervisor kills the child 1 s past the
# call's time limit, and a fresh one runs with that lane passive from
# t = 0, the fault naming the limit and the script.  A save that makes a
# plugin's init hang the same way is a death outside any step: the status
# line names the script.  A plugin that hangs by the wall clock kills its
# replay too: replayed once, then the status line.  The child is the
# TUI's only child process, and the contained one: seccomp filter mode 2
# in /proc/PID/status (0 with --trust, where it is only a process).
#
# usage: test_tui_kill.sh SOURCE_ROOT COMMAND...   (as test_tui.sh)

. "$(dirname "$0")/tui_lib.sh"   # reads SOURCE_ROOT COMMAND... from the arguments

four_lanes "$SRC"
scenario_on_a builtin.lua passive pid fuzzy_pid
seccomp() { awk '/^Seccomp:/ { print $2 }' "/proc/$1/status" 2>/dev/null; }
one() { [ -n "$1" ] && [ "$(echo "$1" | grep -c .)" -eq 1 ]; }
no_child() { [ -z "$(sim_pids)" ]; }

start_tui 100 40 builtin.lua
need "starts" wait_for "cab roll acceleration" 10
need "runs to 1 s" until_t 1 10
child=$(sim_pids)
need "one simulation child ($child)" one "$child"
check "the child runs under the seccomp filter (mode $(seccomp "$child"))" [ "$(seccomp "$child")" = 2 ]
kill -KILL "$child"
check "the status line says the child was killed, and when" \
    wait_for "^ simulation child killed by signal 9 \(Killed\) at t=[0-9]+\.[0-9]+ s; r starts a fresh one" 5
check "the charts of the last snapshot stay" wait_for "cab roll acceleration" 2
check "the bottom line says which keys work" wait_for "^ r restart  \? help  q quit" 2
check "the dead child is reaped" until_true 3 no_child
keys ?
check "the help opens" wait_for "cablab keys" 3
keys Escape
check "and closes" wait_gone "cablab keys" 3
sleep 1
check "a second later the loss is still shown (nothing restarts by itself)" wait_for "^ simulation child killed" 1
keys r
check "r: the status line is back" wait_for "^ cablab  builtin.lua  road A" 10
fresh=$(sim_pids)
check "r: one fresh child ($fresh, the old one $child)" one "$fresh"
check "r: a new process" [ "$fresh" != "$child" ]
t1=$(sim_t)
check "r: simulated time advances again (past $t1 s)" until_t "${t1:-0}" 10
keys q
check "q exits with status 0" [ "$(wait_exit 5)" = "EXIT=0" ]

# A step that hangs in C: 16 MiB string comparisons between two ticks of
# the hook.  The call's time limit is 2 s; the supervisor kills 1 s later.
mkdir -p "$TMP/hostile"
cp "$SRC/tests/hostile/plugins/step_attack.lua" "$TMP/hostile/"
cat > "$TMP/attack.lua" <<'LUA'
return cablab.scenario {
  road = { kind = "iso8608", class = "A", speed = 10, seed = 1 },
  controllers = { "passive", "hostile/step_attack.lua" },
  step_attack = { attack = "strcmp" },
}
LUA
start_tui 100 40 attack.lua
need "a hanging step: starts" wait_for "cab roll acceleration|not responding" 10
check "a hanging step: first not responding, with the lane" wait_for "simulation not responding: lane 2 step_attack, step" 5
check "a hanging step: then killed and run again, the lane's fault naming the limit and the script" \
    wait_for "^ fault: step_attack: [./]*hostile/step_attack\.lua: killed: still running 1\.0 s past the" 15
check "a hanging step: the run goes on" until_t 0.5 10
keys ?
check "a hanging step: the help opens" wait_for "cablab keys" 3
keys Escape
# The hangs from here on compare a 24 MiB string of NULs with itself
# (32 MiB passes the scripts' 64 MiB while it is built): 24 Mi calls of
# strcoll in C, about 0.15 s a comparison, and two instructions each, so
# the instruction hook ticks once in some 50 of them (about 7 s) and only
# the supervising process sees the call's time run out.  (A loop
# with fewer comparisons to its instructions let the hook tick within the
# second between the call's time limit and the kill on a fast machine: the
# child then ends the call itself, and the lane's fault replaces the kill
# these checks wait for.)
HANG='local x = ("\0"):rep(3 * 2^23)
    while true do
      if x < x then end if x < x then end if x < x then end if x < x then end
      if x < x then end if x < x then end if x < x then end if x < x then end
      if x < x then end if x < x then end if x < x then end if x < x then end
      if x < x then end if x < x then end if x < x then end if x < x then end
    end'
cat > "$TMP/hostile/init_hang.lua" <<LUA
return cablab.controller {
  name = "init_hang",
  init = function(self)
    $HANG
  end,
  step = function(self) return 0, 0, 0, 0 end,
}
LUA
scenario_on_a attack.lua.new passive hostile/init_hang.lua
mv "$TMP/attack.lua.new" "$TMP/attack.lua"
check "a hanging init after a save: killed, the status line names the limit and the script" \
    wait_for "^ simulation child killed at t=[0-9.]+ s in [./]*hostile/init_hang\.lua: still running 1\.0 s past the" 15
keys q
check "a hanging step: q exits with status 0" [ "$(wait_exit 5)" = "EXIT=0" ]

# A plugin that hangs by the wall clock, not the simulated time, kills
# the replay too, earlier: it is replayed once per controller, so that
# ends on the status line, and no further child is started.  The hang
# must begin while the first child is running the plugin's steps, or it
# is a hang from the first step (checked above): the deadline is MARGIN
# whole seconds after the file is written, and the run must be past
# 0.1 s of simulated time before it.  A machine too loaded for that
# tries again with twice the margin.
wall_plugin() {
    deadline=$(($(date +%s) + $1))
    cat > "$TMP/wall.lua" <<LUA
return cablab.controller {
  name = "wall",
  step = function(self, s)
    if os.time() >= $deadline then
      $HANG
    end
    return 0, 0, 0, 0
  end,
}
LUA
}
before_deadline() { [ "$(date +%s)" -lt "$deadline" ]; }
scenario_on_a wall_clock.lua passive wall.lua
# wall_try: one start of the wall-clock scenario, through the kill of the
# replay.  0 when every stage came; 1 when the child ended a hang itself
# (the hook ticked within the second before the kill: the lane's fault,
# not the supervisor's path); 2 when a stage failed otherwise.  STAGE is
# the stage it got to: 1 start, 2 replay, 3 not responding, 4 kill.
self_ended() { screen | grep -Eq "^ fault: wall: .*time limit exceeded"; }
wall_try() {
    margin=3 ran=0
    for try in 1 2 3; do
        wall_plugin "$margin"
        start_tui 160 40 wall_clock.lua
        wait_for "cab roll acceleration" 10 && until_t 0.1 "$margin" && before_deadline && { ran=1; break; }
        margin=$((margin * 2))
    done
    STAGE=1
    [ "$ran" = 1 ] || return 2
    STAGE=2
    wait_for "^ replaying to t=[0-9.]+ s with wall passive from there: \./wall\.lua: killed" 20 ||
        { self_ended && return 1; return 2; }
    STAGE=3
    wait_for "^ simulation not responding: lane 2 wall, step" 5 || { self_ended && return 1; return 2; }
    STAGE=4
    wait_for "^ simulation child killed at t=0\.00 s in \./wall\.lua: still running 1\.0 s past the time limit of its call; r starts" 20 ||
        { self_ended && return 1; return 2; }
    STAGE=5
    return 0
}
# The hook's phase against the call's start is chance: a few starts, so
# that the supervisor's path is seen whatever the machine's speed.
attempts=0
while :; do
    attempts=$((attempts + 1))
    wall_try; rc=$?
    [ "$rc" = 1 ] && [ "$attempts" -lt 6 ] || break
    echo "  (start $attempts: the child ended the hang itself at stage $STAGE; again)"
done
reached() { [ "$rc" = 0 ] || [ "$STAGE" -gt "$1" ]; }
need "wall clock: starts, and runs the plugin before its deadline (margin $margin s, start $attempts)" reached 1
check "wall clock: replayed once" reached 2
check "wall clock: the replay does not respond" reached 3
check "wall clock: the replay hangs too, and is killed: the status line names the script" [ "$rc" = 0 ]
sleep 2
check "wall clock: two seconds later still so, no child" no_child
check "wall clock: the status line too" wait_for "^ simulation child killed at t=0\.00 s in \./wall\.lua" 1
keys q
check "wall clock: q exits with status 0" [ "$(wait_exit 5)" = "EXIT=0" ]

# --trust: still a child process, without the filter
start_tui 100 40 --trust four.lua
need "--trust: starts" wait_for "cab roll acceleration" 10
child=$(sim_pids)
need "--trust: one child ($child)" one "$child"
check "--trust: the child runs without the filter (mode $(seccomp "$child"))" [ "$(seccomp "$child")" = 0 ]
keys q
check "--trust: q exits with status 0" [ "$(wait_exit 5)" = "EXIT=0" ]

finish
