#!/usr/bin/env bash
# setup.sh -- installs what cablab needs on Debian (only what is missing)
# and builds it into build/.  Safe to run again: it does only what is left.
set -euo pipefail
cd "$(dirname "$0")"

# gnuplot-nox draws the --plot figures (its cairo terminals: png, svg, pdf);
# man-db renders the man page in the tests; parallel runs the batch example;
# time (GNU time) measures the CPU time of a run in the tests of the limits;
# libseccomp-dev is the filter of the contained runs (docs/security.md).
packages=(meson ninja-build pkg-config gcc liblua5.4-dev libncurses-dev libgsl-dev libseccomp-dev tmux python3 gnuplot-nox man-db parallel time)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup.sh: installing ${missing[*]}"
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq "${missing[@]}" >/dev/null
fi

[ -f build/build.ninja ] || meson setup build >/dev/null
echo "setup.sh: building into build/ (under a minute the first time)"
ninja -C build >/dev/null
echo "setup.sh: built build/src/app/cablab"
