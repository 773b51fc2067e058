#!/bin/sh
# test_tui_leak.sh -- 100 hot reloads of a scenario whose every load leaves
# failed inner runs holding Lua controllers (each holds a megabyte): the
# resident memory of the TUI's simulation child, where the reloads run,
# stays under 100 MB.  Before, each reload kept its whole Lua state alive
# and the process grew by tens of MB a reload.
#
# usage: test_tui_leak.sh SOURCE_ROOT COMMAND...   (as test_tui.sh)

. "$(dirname "$0")/tui_lib.sh"   # reads SOURCE_ROOT COMMAND... from the arguments

RELOADS=100
LIMIT_KB=102400
# Under AddressSanitizer freed memory waits in a quarantine of up to 256 MB
# before it is reused, which would count as resident here; without it the
# sanitizer build measures what the plain one does (any other build ignores
# the variable).
TUI_ENV="ASAN_OPTIONS=${ASAN_OPTIONS:+$ASAN_OPTIONS:}quarantine_size_mb=0:thread_local_quarantine_size_kb=0"
cat > "$TMP/hold.lua" <<'LUA'
return cablab.controller { init = function(self) self.big = string.rep("x", 1e6) end,
  step = function() return 0, 0, 0, 0 end }
LUA
# scenario N: the leaking load, with N in a comment so that every save is a change on disk
scenario() {
    cat > "$TMP/.leak.new" <<LUA
-- save $1
for i = 1, 3 do
  pcall(cablab.run, cablab.scenario { duration = 0.5, settle = 0, controllers = { "hold.lua", "nonexistent.lua" } })
end
return cablab.scenario { name = "leak", duration = 3600, controllers = { "passive", "hold.lua" } }
LUA
    mv "$TMP/.leak.new" "$TMP/leak.lua"
}
rss_kb() { awk '/^VmRSS:/ { print $2 }' "/proc/$1/status" 2>/dev/null; }
under() { [ -n "$1" ] && [ "$1" -lt "$2" ]; }

scenario 0
start_tui 100 40 leak.lua
need "starts" wait_for "cab roll acceleration" 10
pid=$(sim_pids)
need "one simulation child ($pid)" [ "$(echo "$pid" | grep -c .)" -eq 1 ]
first=$(rss_kb "$pid")
i=1
while [ "$i" -le "$RELOADS" ]; do
    scenario "$i"
    sleep 0.2        # longer than the 0.1 s quiet time: each save is its own reload
    i=$((i + 1))
done
check "the last save reloaded" wait_for "reloaded [0-9:]+" 3
sleep 1
last=$(rss_kb "$pid")
check "resident memory after $RELOADS reloads: $first kB at start, $last kB now (under $LIMIT_KB kB)" \
    under "$last" "$LIMIT_KB"
keys q
check "quits with 0" [ "$(wait_exit 5)" = "EXIT=0" ]
finish
