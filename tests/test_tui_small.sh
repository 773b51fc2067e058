#!/bin/sh
# test_tui_small.sh -- the default 80 x 24 terminal: the legend still names
# every controller on the heave chart, the key line fits with every key in
# it (abbreviated), the help overlay has a frame, and two exports in the
# same second never replace each other.
#
# usage: test_tui_small.sh SOURCE_ROOT COMMAND...   (as test_tui.sh)

. "$(dirname "$0")/tui_lib.sh"   # reads SOURCE_ROOT COMMAND... from the arguments

four_lanes "$SRC"
# five lanes, as the paper scenarios have: their full legend needs 94 columns
sed 's/"passive", "pid"/"passive", "mpc", "pid"/' "$TMP/four.lua" > "$TMP/five.lua"
start_tui 80 24 five.lua
need "starts at 80 x 24" wait_for "cab roll acceleration" 10
check "the legend names the controllers" wait_for "heave acceleration.*passive.*skyhook" 2
check "the key line has every key" wait_for "^ \\?:help q:quit spc:pause \\+-:x cC:road \\[\\]:m/s bB:bump 1-9:on r:rst e:csv y:lock" 2
# Every second of the next minute already has its export, so both exports
# below collide whatever the clock does (a test that pressed e twice and
# hoped for one second failed on a slow machine).
now=$(date +%s)
for s in $(seq 0 59); do
    echo taken > "$TMP/cablab-export-$(date +%Y%m%d-%H%M%S -d "@$((now + s))").csv"
done
keys e
check "an export in a taken second gets -2" wait_for "exported .* rows to cablab-export-[0-9-]*-2.csv" 3
keys e
files() { [ "$(ls "$TMP"/cablab-export-*.csv | wc -l)" -eq 62 ]; }
check "the next one makes a file too" until_true 3 files
check "no export replaced one" [ "$(grep -lx taken "$TMP"/cablab-export-*.csv | wc -l)" -eq 60 ]
keys '?'
check "the help has a frame" wait_for "┌─+┐" 2
keys '?'
keys q
check "quits with 0" [ "$(wait_exit 5)" = "EXIT=0" ]
finish
