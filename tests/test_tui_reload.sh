#!/bin/sh
# test_tui_reload.sh -- hot reload seen through tmux: a changed parameter
# takes over while the road runs on; a syntax error in the scenario or in
# a plugin shows file:line while the last good version keeps running;
# fixing it recovers.  Once with inotify, once with the stat() fallback.
#
# usage: test_tui_reload.sh SOURCE_ROOT COMMAND...   (as test_tui.sh)

. "$(dirname "$0")/tui_lib.sh"   # reads SOURCE_ROOT COMMAND... from the arguments

mkdir -p "$TMP/plugins"
cp "$SRC/plugins/skyhook.lua" "$TMP/plugins/"
SCN=reload.lua

# scenario C_SKY [BROKEN]: writes the scenario the way editors save, to a
# temporary file renamed over it; BROKEN puts a syntax error on line 3.
scenario() {
    {
        echo 'return cablab.scenario {'
        echo '  name = "reload test",'
        if [ -n "$2" ]; then echo '  road = { class = "A" speed = 10 },'; else echo '  road = { class = "A", speed = 10 },'; fi
        echo '  controllers = { "passive", "plugins/skyhook.lua" },'
        echo "  skyhook = { c_sky = $1 },"
        echo '}'
    } > "$TMP/.$SCN.new"
    mv "$TMP/.$SCN.new" "$TMP/$SCN"
}

# How long a reload may take to show [s].  A save is noticed within
# WATCH_POLL_MS (250 ms) and a reload costs about 0.1 s of CPU, so a quiet
# machine shows it in well under a second; the bound is for a machine
# shared by eight test jobs, and a reload that never happens fails it all
# the same.
RELOAD_S=10

moving() { # the simulated time goes on (and was not restarted)
    a=$(sim_t); sleep 0.4; b=$(sim_t)
    less "$a" "$b" && less "$1" "$a"
}

run_case() { # run_case LABEL: the whole story on the running TUI
    label=$1
    scenario 8000
    start_tui 100 40 "$SCN"
    need "$label: starts" wait_for "cab roll acceleration" 10
    sleep 0.5
    t0=$(sim_t)
    scenario 4000
    check "$label: a changed parameter reloads" wait_for "reloaded [0-9]{2}:[0-9]{2}:[0-9]{2}" "$RELOAD_S"
    check "$label: the road runs on after the reload" moving "$t0"
    t0=$(sim_t)
    scenario 4000 broken
    check "$label: a syntax error shows file and line" wait_for "error: .*$SCN:3:" "$RELOAD_S"
    check "$label: the status line says the reload failed" wait_for "reload failed"
    check "$label: the last good version keeps running" moving "$t0"
    scenario 6000
    check "$label: fixing it recovers" wait_gone "reload failed" "$RELOAD_S"
    check "$label: recovered status" wait_for "reloaded [0-9:]+"
    t0=$(sim_t)
    sed 's/^return cablab.controller {/return cablab.controller {{/' "$SRC/plugins/skyhook.lua" > "$TMP/plugins/.new"
    mv "$TMP/plugins/.new" "$TMP/plugins/skyhook.lua"
    check "$label: an error in a plugin shows its file and line" wait_for "error: .*skyhook\.lua:[0-9]+:" "$RELOAD_S"
    check "$label: still running" moving "$t0"
    cp "$SRC/plugins/skyhook.lua" "$TMP/plugins/.new"
    mv "$TMP/plugins/.new" "$TMP/plugins/skyhook.lua"
    check "$label: fixing the plugin recovers" wait_gone "reload failed" "$RELOAD_S"
    keys q
    check "$label: quits with 0" [ "$(wait_exit 5)" = "EXIT=0" ]
}

run_case inotify
TUI_ENV="CABLAB_WATCH=poll" run_case polling

finish
