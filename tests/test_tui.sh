#!/bin/sh
# test_tui.sh -- the TUI seen through tmux: layout, live traces, every key
# (a road key restarts the running RMS) and a clean quit.
#
# usage: test_tui.sh SOURCE_ROOT COMMAND...   (COMMAND runs the TUI, e.g.
# "build/src/app/cablab tui").  The scenario (four controllers, one of
# them SOURCE_ROOT's plugins/skyhook.lua) is written to a temporary
# directory that is also the working directory (exports land there).

. "$(dirname "$0")/tui_lib.sh"   # reads SOURCE_ROOT COMMAND... from the arguments

four_lanes "$SRC"
SCN=four.lua
BRAILLE=$(printf '\342[\240-\243]')     # U+2801..U+28FF in UTF-8, for a byte-wise grep

# --help lists the keys without touching the terminal
check "--help lists the keys" sh -c "$TUI --help | grep -q 'space' && $TUI --help | grep -q 'quit'"

start_tui 100 40 "$SCN"
need "three charts" wait_for "cab roll acceleration" 10
check "RMS values appear (after the settling time)" wait_for '^ heave m/s\^2 +[0-9]+\.[0-9]+' 5
s=$(screen)
check "heave chart" sh -c "echo \"\$0\" | grep -q 'cab heave acceleration \[m/s^2\]'" "$s"
check "pitch chart" sh -c "echo \"\$0\" | grep -q 'cab pitch acceleration \[rad/s^2\]'" "$s"
check "time axis" sh -c "echo \"\$0\" | grep -q 't \[s\]'" "$s"
check "braille traces" sh -c "echo \"\$0\" | LC_ALL=C grep -q '$BRAILLE'" "$s"
# the RMS table: a numbered column per controller (four.lua lists 4), one
# value per column in each row
ncol=$(echo "$s" | grep '^ RMS' | grep -o ' [1-9] [^ ]' | wc -l)
check "RMS table has a column per controller ($ncol of 4)" [ "$ncol" -eq 4 ]
nval=$(screen | grep '^ heave m/s^2' | grep -Eo '[0-9]+\.[0-9]+' | wc -l)
check "a heave RMS per controller ($nval of $ncol)" [ "$nval" -eq "$ncol" ]
check "best value marked" sh -c "screen() { $T capture-pane -p -t tui; }; screen | grep '^ heave' | grep -q '\*'"

t1=$(sim_t); c1=$(screen | sed -n 2,12p)
check "time moves (past $t1 s)" until_t "$t1" 5
sleep 0.5; c2=$(screen | sed -n 2,12p)
check "traces change" [ "$c1" != "$c2" ]

keys Space
check "pause shown" wait_for "PAUSED"
check "pause stops time" until_true 5 steady
p1=$(sim_t); sleep 0.7; p2=$(sim_t)
check "and it stays stopped ($p1 = $p2)" [ "$p1" = "$p2" ]
keys Space
check "run again" wait_gone "PAUSED"
check "time moves after pause" until_t "$p2" 5

keys +
check "speed x2" wait_for " x2 "
keys - -
check "speed x0.5" wait_for " x0.5 "
keys + + + +
check "speed x10" wait_for " x10 "
# A paced run never goes faster than its speed, so more than 2 simulated
# seconds per wall second can only be a speed above x1.  The bound is that
# loose (x10 is 10) because a loaded machine starves the run: four lanes
# cost about 0.02 s of CPU per simulated second, so even a tenth of a core
# gives 5; the wall time is read around the two readings of t, which can
# only make the rate look lower.
w0=$(date +%s.%N); a=$(sim_t); sleep 2; b=$(sim_t); w1=$(date +%s.%N)
check "x10 runs faster than x1 can ($a -> $b s in $(awk -v a="$w0" -v b="$w1" 'BEGIN { printf "%.1f", b - a }') s)" \
    awk -v a="$a" -v b="$b" -v w0="$w0" -v w1="$w1" 'BEGIN { exit !((b - a) / (w1 - w0) > 2) }'

road=$(screen | head -1 | sed -n 's/.* road \([A-H]\) .*/\1/p')
next=$(echo "$road" | tr 'A-G' 'B-H')
keys c
check "road class up ($road -> $next)" wait_for " road $next "
keys C
check "road class down" wait_for " road $road "

# A road key restarts the running RMS, and the table's header says from
# when.  Paused, so that no step counts after the restart: every cell is
# "-" (settling) and the header's time is the one on the status line.
check "RMS figures again after the settling time (c and C restarted them)" wait_for '^ heave m/s\^2 +[0-9]+\.[0-9]+' 5
need "paused for the RMS restart" pause
tp=$(sim_t)
keys c
check "c: the header says the RMS counts from t=$tp s" wait_for "^ RMS from t=[0-9]+\.[0-9] s +1 passive" 3
# the header of an earlier restart may still be on screen until the
# simulation's next snapshot arrives: wait for the new one
from_key() {
    from=$(screen | sed -n 's/^ RMS from t=\([0-9.]*\) s .*/\1/p')
    awk -v a="$from" -v b="$tp" 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(d <= 0.051) }'
}
check "c: from the time of the key ($tp s)" until_true 3 from_key
check "c: every RMS figure starts again" wait_for '^ heave m/s\^2 +- +- +- +-$' 2
keys C Space
check "run again after the RMS restart" wait_gone "PAUSED"

v=$(screen | head -1 | sed -n 's/.* \([0-9.]*\) m\/s .*/\1/p')
keys ]
check "vehicle speed up from $v" wait_for " $(awk -v v="$v" 'BEGIN { printf "%.1f", int(v) + 1 }') m/s "
keys [
check "vehicle speed down" wait_for " $v m/s "

keys 2
check "controller 2 off" wait_for " 2:[^ ]*\(off\)"
keys 2
check "controller 2 on" wait_gone "\(off\)"

keys y
check "y scale locked" wait_for "y locked"
keys y
check "y scale unlocked" wait_gone "y locked"

# passes T SECONDS: the simulated time gets a simulated second past T (a
# frozen screen keeps its title and its old t) within SECONDS.
passes() {
    n=$(( $2 * 10 ))
    while [ "$n" -gt 0 ]; do
        less "$(awk -v t="$1" 'BEGIN { print t + 1 }')" "$(sim_t)" && return 0
        sleep 0.1
        n=$((n - 1))
    done
    return 1
}
tb=$(sim_t)
keys b B
check "bumps do not stop it (from t $tb s)" passes "$tb" 10

keys e
check "export noted" wait_for "exported [0-9]+ rows to cablab-export-"
f=$(ls "$TMP"/cablab-export-*.csv 2>/dev/null | head -1)
check "export file written" [ -s "$f" ]
check "export header" sh -c "head -1 '$f' | grep -q '^t,.*_heave,.*_pitch,.*_roll'"
check "no temporary file left" sh -c "! ls -a '$TMP' | grep -q tmp"

keys ?
check "help overlay" wait_for "cablab keys"
check "help lists restart" wait_for "restart"
keys ?
check "help closes" wait_gone "cablab keys"

keys r
back() { t=$(sim_t); [ -n "$t" ] && less "$t" "$b"; }
check "restart brings time back (before $b s)" until_true 5 back

keys q
check "q exits with status 0" [ "$(wait_exit 5)" = "EXIT=0" ]

finish
