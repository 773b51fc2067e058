#!/bin/sh
# test_tui_hang.sh -- the TUI under a plugin whose step never returns
# (issue 14): the screen still redraws and says what does not respond,
# and q, SIGTERM, SIGHUP, SIGINT, Ctrl-C and closing the terminal each end
# the process promptly (END_S), the terminal restored; so does input that
# ends.  Then a reload that blocks for a while (a trusted scenario that
# sleeps): the screen says so, and comes back when the reload returns.
#
# --budget 1e12 lifts the per-call limits (the wall-clock one is budget x
# 40 ns, hours), so only the TUI's own design can get out of the loop.
#
# usage: test_tui_hang.sh SOURCE_ROOT COMMAND...   (as test_tui.sh)

. "$(dirname "$0")/tui_lib.sh"   # reads SOURCE_ROOT COMMAND... from the arguments

mkdir -p "$TMP/plugins"
cat > "$TMP/plugins/hang.lua" <<'LUA'
return cablab.controller {
  name = "hang",
  step = function(self, s, dt)
    while true do end
  end,
}
LUA
cat > "$TMP/hang.lua" <<'LUA'
return cablab.scenario {
  name = "TUI test: a plugin that hangs",
  road = { kind = "iso8608", class = "A", speed = 10, seed = 1 },
  controllers = { "passive", "plugins/hang.lua" },
}
LUA
ARGS="--budget 1e12 hang.lua"
# A ThreadSanitizer build otherwise sleeps a second in exit, on purpose.
export TSAN_OPTIONS="${TSAN_OPTIONS:+$TSAN_OPTIONS:}atexit_sleep_ms=0"

# Wall-time bounds, the only clock a hung process can be judged by, loose
# enough for a machine shared by eight test jobs.  END_S: the TUI waits
# QUIT_WAIT_S (0.3 s) for the worker and then leaves without it, a few
# milliseconds of CPU; 3 s still fails a TUI that waits for the hung step
# (forever) or for seconds.  SHOW_S: a redraw that should come within a
# frame or two.
END_S=3
SHOW_S=5

now() { date +%s.%N; }
# within START SECONDS: 0 if less than SECONDS have passed since START.
within() { awk -v a="$1" -v b="$(now)" -v s="$2" 'BEGIN { exit !(b - a < s) }'; }
# alive PID: 0 while PID runs.  A zombie has ended: when the shell that
# waits for it dies with the pane, reaping it is up to init, in its time.
alive() {
    st=$(sed 's/.*) //' "/proc/$1/stat" 2>/dev/null | cut -d' ' -f1)
    [ -n "$st" ] && [ "$st" != Z ]
}
dead() { ! alive "$1"; }
# gone PID SECONDS: 0 once PID has ended (saying after how long), 1 if it
# is still there after SECONDS.
gone() {
    g0=$(now)
    while alive "$1"; do
        within "$g0" "$2" || return 1
        sleep 0.02
    done
    echo "  ended after $(awk -v a="$g0" -v b="$(now)" 'BEGIN { printf "%.2f", b - a }') s"
}
alternate() { [ "$($T display -p -t tui '#{alternate_on}')" = 1 ]; }
stuck_for() { screen | head -1 | sed -n 's/.*not responding: .*, for \([0-9.]*\) s.*/\1/p'; }

# start_hung LABEL: the TUI in the hang, not responding for 2 s
start_hung() {
    start_tui 100 40 "$ARGS"
    need "$1: starts" wait_for "cab roll acceleration|not responding" 10
    sleep 2
    pid=$(tui_pid)
    need "$1: the TUI's pid ($pid)" [ -n "$pid" ]
}

start_hung q
check "q: the status line names the lane and says since when" wait_for "simulation not responding: lane 2 hang, step, for [0-9.]+ s" "$SHOW_S"
a=$(stuck_for); sleep 1; b=$(stuck_for)
check "q: the screen still redraws ($a s -> $b s)" less "$a" "$b"
check "q: the charts of the last frame stay" wait_for "cab roll acceleration" "$SHOW_S"
keys ?
check "q: the help opens while it hangs" wait_for "cablab keys" "$SHOW_S"
keys Escape
check "q: and closes" wait_gone "cablab keys" "$SHOW_S"
keys q
check "q: ends the process within $END_S s" gone "$pid" "$END_S"
check "q: exit status 0" [ "$(wait_exit 2)" = "EXIT=0" ]

for how in TERM HUP INT C-c; do
    case $how in C-c) sig=Ctrl-C ;; *) sig=SIG$how ;; esac
    start_hung "$sig"
    check "$sig: the TUI has the alternate screen" alternate
    case $how in C-c) keys C-c ;; *) kill -"$how" "$pid" ;; esac
    check "$sig: ends the process within $END_S s" gone "$pid" "$END_S"
    check "$sig: exit status 0" [ "$(wait_exit 2)" = "EXIT=0" ]
    check "$sig: the terminal is restored" sh -c "! $T display -p -t tui '#{alternate_on}' | grep -q 1"
done

# Input that ends (here at once) rather than spinning on it.
start_tui 100 40 "$ARGS < /dev/null"
check "end of input: ends the process" [ "$(wait_exit 3)" = "EXIT=0" ]

# A reload that blocks: a trusted scenario waiting in os.execute, which no
# instruction budget sees.
slow() { # slow SECONDS: the scenario, made to sleep that long when it loads
    { [ "$1" -gt 0 ] && echo "os.execute('sleep $1')"
      echo 'return cablab.scenario { road = { class = "A", speed = 10 }, controllers = { "passive" } }'
    } > "$TMP/.slow.new"
    mv "$TMP/.slow.new" "$TMP/slow.lua"
}
slow 0
start_tui 100 40 --trust slow.lua
need "slow reload: starts" wait_for "cab roll acceleration" 10
slow 3
check "slow reload: the status line says the reload does not respond" wait_for "simulation not responding: reload, for" 3
check "slow reload: the screen comes back when it returns" wait_gone "not responding" "$SHOW_S"
check "slow reload: and says it reloaded" wait_for "reloaded [0-9:]+" "$SHOW_S"
slow 30
need "slow reload: stuck again" wait_for "simulation not responding: reload, for" 3
pid=$(tui_pid)
# the simulation child, the shell of os.execute and its sleep
descendants() { for k in $(pgrep -P "$1"); do echo "$k"; descendants "$k"; done; }
kids=$(descendants "$pid")
keys q
check "slow reload: q ends the process within $END_S s" gone "$pid" "$END_S"
kill $kids 2>/dev/null       # the sleep the scenario started outlives the TUI and its child

# Closing the terminal: the pane goes, with no process left spinning.
start_hung "closed pane"
$T kill-pane -t tui
check "closed pane: ends the process within $END_S s" gone "$pid" "$END_S"
sleep 2
check "closed pane: no process left after 2 s" dead "$pid"
if alive "$pid"; then
    ps -o pid,pcpu,stat,args -p "$pid"
    kill -9 "$pid"
fi

finish
