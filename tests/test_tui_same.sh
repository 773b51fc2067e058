#!/bin/sh
# test_tui_same.sh -- a hot reload that changes nothing changes nothing: the
# TUI runs passive and MPC, the unchanged scenario is saved again twice
# (as editors save: a new file renamed over the old), and the running RMS
# on the screen then equals a headless run of the same length within 1 %.
#
# usage: test_tui_same.sh SOURCE_ROOT COMMAND...   (as test_tui.sh)

. "$(dirname "$0")/tui_lib.sh"   # reads SOURCE_ROOT COMMAND... from the arguments

CABLAB=${TUI% tui}
cat > "$TMP/same.lua" <<'LUA'
return cablab.scenario {
  name = "unchanged reload",
  duration = 600,
  road = { kind = "iso8608", class = "A", speed = 10, seed = 1 },
  controllers = { "passive", "mpc" },
}
LUA
save_again() { cp "$TMP/same.lua" "$TMP/.same.new" && mv "$TMP/.same.new" "$TMP/same.lua"; }
# rms ROW COLUMN: a number of the RMS table on the screen (column 1 passive)
rms() { screen | grep -E "^ *$1 " | head -1 | tr ' ' '\n' | grep -E '^[0-9]+\.[0-9]+$' | sed -n "$2p"; }
near() { awk -v a="$1" -v b="$2" 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(b > 0 && d <= 0.01 * b) }'; }

start_tui 110 40 same.lua
need "starts" wait_for "cab roll acceleration" 10
need "runs to 3 s" until_t 3
save_again
check "the first save reloads" wait_for "reloaded [0-9:]+" 2
need "runs to 5 s" until_t 5
save_again
sleep 1
need "runs to 8 s" until_t 8
need "paused" pause
t=$(sim_t)
screen > "$TMP/screen"
keys q
need "paused at a time ($t)" [ -n "$t" ]
check "the figures count from the start, not from a reload" sh -c "! grep -q 'RMS from' '$TMP/screen'"
"$CABLAB" run "$TMP/same.lua" --set duration="$t" > "$TMP/headless" || fail "headless run"
for row in heave pitch; do
    for col in 1 2; do
        tui=$(grep -E "^ *$row " "$TMP/screen" | head -1 | tr ' ' '\n' | grep -E '^[0-9]+\.[0-9]+$' | sed -n "${col}p")
        ref=$(grep -E "^$row rms" "$TMP/headless" | tr ' ' '\n' | grep -E '^[0-9]+\.[0-9]+$' | sed -n "${col}p")
        check "$row RMS of lane $col after two unchanged reloads: TUI $tui, headless $ref (1 %)" near "$tui" "$ref"
    done
done
finish
