#!/bin/sh
# test_tui_screen.sh -- the TUI on other screens: resized while running
# (large enough, too small, large, back), in ASCII when asked and when
# the locale is not UTF-8.
#
# usage: test_tui_screen.sh SOURCE_ROOT COMMAND...   (as test_tui.sh)

. "$(dirname "$0")/tui_lib.sh"   # reads SOURCE_ROOT COMMAND... from the arguments

four_lanes "$SRC"
SCN=four.lua
BRAILLE=$(printf '\342[\240-\243]')     # U+2801..U+28FF in UTF-8, for a byte-wise grep
no_braille() { ! screen | LC_ALL=C grep -q "$BRAILLE"; }
glyphs() { screen | sed -n 2,12p | grep -q '[*+]'; }

start_tui 100 40 "$SCN"
need "starts" wait_for "cab roll acceleration" 10
$T resize-window -t tui -x 60 -y 20
check "60x20 still draws the charts" wait_for "cab roll acceleration"
check "60x20 keeps the table" wait_for "^ roll  rad/s"
check "60x20 keeps the status line" wait_for "^ cablab .* t [0-9.]+ s"
$T resize-window -t tui -x 50 -y 15
check "50x15 says too small" wait_for "terminal too small \(need 60x20, have 50x15\)"
$T resize-window -t tui -x 200 -y 60
check "200x60 draws the charts" wait_for "cab roll acceleration"
check "200x60 table" wait_for "^ heave m/s\^2 +[0-9]"
$T resize-window -t tui -x 100 -y 40
check "back to 100x40" wait_for "cab roll acceleration"
check "back to 100x40: no garbage left of the too-small message" wait_gone "too small"
keys q
check "quits with 0 after the resizes" [ "$(wait_exit 5)" = "EXIT=0" ]

start_tui 100 40 --ascii "$SCN"
need "--ascii draws" wait_for "cab roll acceleration" 10
check "--ascii traces in glyphs" until_true 5 glyphs
check "--ascii has no braille" no_braille
keys q
check "--ascii quits with 0" [ "$(wait_exit 5)" = "EXIT=0" ]

TUI_ENV="LANG=C LC_ALL=C" start_tui 100 40 "$SCN"
need "C locale draws" wait_for "cab roll acceleration" 10
check "C locale traces in glyphs" until_true 5 glyphs
check "C locale falls back to ASCII" no_braille
keys q
check "C locale quits with 0" [ "$(wait_exit 5)" = "EXIT=0" ]

finish
