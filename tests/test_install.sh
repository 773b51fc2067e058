#!/usr/bin/env bash
# test_install.sh -- `meson install --destdir` puts the binary, the man page
# and the data (scenarios, plugins, lua, lab handouts) in place, and the
# installed binary runs a shipped scenario from another directory, finding
# its plugins in the installed data, not in this source tree.  The man page
# renders.  Usage: test_install.sh SOURCE_ROOT BUILD_ROOT
set -euo pipefail
src=$1 build=$2
dest=$(mktemp -d)
trap 'rm -rf "$dest"' EXIT
fail=0
check() {  # check WHAT COMMAND...
  local what=$1; shift
  if "$@" >/dev/null 2>&1; then echo "ok   $what"; else echo "FAIL $what"; fail=1; fi
}

meson install -C "$build" --no-rebuild --destdir "$dest" >/dev/null
bin=$(find "$dest" -path '*/bin/cablab' -type f)
root=${bin%/bin/cablab}
data=$(find "$dest" -type d -path '*/share/cablab' | head -n 1)
check "the binary is installed ($bin)" test -x "$bin"
check "the man page is installed" test -f "$(find "$dest" -name cablab.1 | head -n 1)"
for f in scenarios/paper_class_a.lua scenarios/gains/class_a_mpc.lua scenarios/labs/lab1_passive.lua \
         plugins/skyhook.lua lua/cablab_lab.lua docs/labs/lab1.md; do
  check "data: $f" test -f "$data/$f"
done

away=$(mktemp -d -p "$dest")
out=$(cd "$away" && env -u CABLAB_DATADIR "$bin" run "$data/scenarios/paper_class_a.lua" --set duration=2)
check "the installed cablab runs a shipped scenario from another directory" grep -q "skyhook" <<<"$out"
out=$(cd "$away" && env -u CABLAB_DATADIR "$bin" lab 1)
check "it finds its data beside itself, not in the source tree" grep -q "handout:   $root/share/cablab/docs" <<<"$out"
check "a program of the installed lua/ runs" \
  bash -c "cd '$away' && env -u CABLAB_DATADIR '$bin' run '$data/lua/lab_skyhook_sweep.lua' --max-sim 1e9"

if command -v man >/dev/null; then
  page=$(MANWIDTH=80 man --warnings -l "$src/docs/cablab.1" 2>"$dest/warnings")
  check "man -l docs/cablab.1 renders" grep -q "cablab - semi-active truck cab suspension" <<<"$page"
  check "without groff warnings" test ! -s "$dest/warnings"
else
  echo "skip man: no man program"
fi
[ "$fail" -eq 0 ] && echo "test_install: passed" || echo "test_install: FAILED"
exit "$fail"
