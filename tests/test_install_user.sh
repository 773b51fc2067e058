#!/usr/bin/env bash
# test_install_user.sh -- the README's way to a `cablab` on PATH, walked by
# a user with no root, as a new user would walk it: a copy of the tree as
# a clone has it, the README's setup command, then the commands of its
# "Getting cablab on PATH" block, as written; then the installed binary runs
# every example of the man page from a directory of its own and inside the
# copy, where the copy's plugins/ must not get in the way.
#
# The test makes the user (so it needs root, as in CI; else it skips) and
# removes it at the end.  It tests the recipe, not the program's memory,
# so the sanitizer run leaves it out.  Usage: test_install_user.sh SOURCE_ROOT
set -uo pipefail
src=$(cd "$1" && pwd -P)
[ "$(id -u)" -eq 0 ] || { echo "SKIP: making a user needs root"; exit 77; }
command -v git >/dev/null && git -C "$src" rev-parse --git-dir >/dev/null 2>&1 ||
  { echo "SKIP: $src is no git checkout"; exit 77; }

user=cablab-u$$
home=$(mktemp -d /tmp/cablab-home-XXXXXX)
cleanup() { userdel "$user" 2>/dev/null; rm -rf "$home"; }
trap cleanup EXIT
trap 'exit 1' INT TERM
useradd -d "$home" -s /bin/bash "$user" || { echo "FAIL: useradd"; exit 1; }
chown "$user:" "$home"
as_user() { runuser -u "$user" -- env -i HOME="$home" PATH="$home/.local/bin:/usr/bin:/bin" \
              LANG=C.UTF-8 bash -c "$1"; }

fail=0
check() {  # check WHAT COMMAND...
  local what=$1; shift
  if "$@" >"$home/last" 2>&1; then echo "ok   $what"
  else echo "FAIL $what"; sed 's/^/     /' "$home/last" | tail -n 15; fail=1; fi
}

# The tracked files as they are now: what a clone of this commit holds.
mkdir "$home/cablab"
git -C "$src" ls-files -z | (cd "$src" && tar --null -T - -cf -) | tar -xf - -C "$home/cablab"
chown -R "$user:" "$home/cablab"

# The README's setup (the packages are there: it only builds), then its
# install block line by line as the shell would take it.
check "./setup.sh as $user" as_user "cd ~/cablab && ./setup.sh"
block=$(awk '/^## Getting `cablab` on PATH/ { on = 1 } on && /^```sh/ { inb = 1; next }
             inb && /^```/ { exit } inb' "$src/README.md")
[ -n "$block" ] || { echo "FAIL: no install block in README.md"; exit 1; }
printf '%s\n' "$block" > "$home/install.sh"
chmod 644 "$home/install.sh"
check "the README's install block" as_user "cd ~/cablab && set -e && . ~/install.sh"
check "cablab is on PATH in ~/.local/bin" test -x "$home/.local/bin/cablab"
check "the man page is installed" test -f "$home/.local/share/man/man1/cablab.1"

# The man page's examples, each as its own command line (\- is -).
examples=$(sed -n '/^\.SH EXAMPLES/,/^\.SH /p' "$src/docs/cablab.1" | sed -n '/^\.nf/,/^\.fi/p' |
           grep -v '^\.' | sed 's/\\-/-/g')
n=$(printf '%s\n' "$examples" | grep -c .)
[ "$n" -ge 5 ] || { echo "FAIL: only $n examples found in docs/cablab.1"; exit 1; }
mkdir "$home/away" && chown "$user:" "$home/away"
# A decoy in the copy: a plugins/skyhook.lua that fails.  Inside the copy the
# shipped scenarios use the copy's own (its tree), so plant it in a folder
# that is the working directory but not the scenario's tree.
mkdir -p "$home/away/plugins"
echo 'error("the working directory was searched")' > "$home/away/plugins/skyhook.lua"
chown -R "$user:" "$home/away"
for where in away cablab; do
  while IFS= read -r ex; do
    [ -n "$ex" ] || continue
    check "in ~/$where: $ex" as_user "cd ~/$where && { $ex ; } >/dev/null"
    for f in $(grep -oE -- '--plot [^ ]+' <<<"$ex" | cut -d' ' -f2); do
      check "in ~/$where: it drew $f" test -s "$home/$where/$f"
    done
  done <<<"$examples"
done
as_user "cd ~/away && cablab run scenarios/paper_class_a.lua --set duration=2 --json" > "$home/run.json"
check "from elsewhere, the shipped scenario is the installed one" \
  grep -qF "\"file\":\"$home/.local/share/cablab/scenarios/paper_class_a.lua\"" "$home/run.json"
[ "$fail" -eq 0 ] && echo "test_install_user: passed" || echo "test_install_user: FAILED"
exit "$fail"
