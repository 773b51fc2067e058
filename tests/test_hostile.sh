#!/usr/bin/env bash
# test_hostile.sh -- the real `cablab run` on hostile scenarios and plugins
# (docs/security.md): each must end within 5 s of CPU with exit status 2 or 3 (never
# a signal, never 0 or 1), a message naming the limit or the refusal, and no
# sanitizer report.
#
#   tests/hostile/*.lua        one attack each; its first line is
#                              "-- expect: STATUS TEXT"
#   plugins/step_attack.lua    the attacks again inside a controller's step,
#                              where the lane must fall back to passive
#   generated here             paths out of the tree, symbolic links, FIFOs
#
# usage: test_hostile.sh CABLAB   (run from the source root)
set -u
. "$(dirname "$0")/shlib.sh" "$@"

# time_instead PART: PART names an instruction budget ("instruction budget
# exceeded (N WHAT)") and stderr has the time limit of that same budget
# instead.  Both guard the same call (docs/security.md), and on a loaded
# machine the wall-clock one can come first.
time_instead() {
    local budget
    budget=$(printf '%s\n' "$1" | sed -n 's/^instruction budget exceeded (\([0-9]*\) \([^)]*\).*/a budget of \1 instructions \2/p')
    [ -n "$budget" ] && grep -qF "time limit exceeded (" "$tmp/err" && grep -qF -- "$budget" "$tmp/err"
}

has_all() {
    local rest=$1
    while :; do
        grep -qF -- "${rest%% && *}" "$tmp/err" || time_instead "${rest%% && *}" || return 1
        [ "$rest" = "${rest#* && }" ] && return 0
        rest=${rest#* && }
    done
}

# expect STATUS WANT ARGS...: cablab ARGS ends in time with STATUS and WANT
# on stderr (each of its parts separated by " && "), and nothing from a
# sanitizer.
expect() {
    local status=$1 want=$2
    shift 2
    # CPU time (user + sys): the limits are CPU limits, and a loaded machine
    # stretches wall time; the kill after 60 s of wall time is a backstop
    # for an attack that blocks
    /usr/bin/time -f "%U %S" -o "$tmp/cpu" timeout 60 "$cablab" "$@" >"$tmp/out" 2>"$tmp/err" </dev/null
    local rc=$? ms
    ms=$(tail -n 1 "$tmp/cpu" | awk '{ printf "%d", 1000 * ($1 + $2) }')
    if [ "$rc" -ne "$status" ]; then fail "cablab $*: exit $rc after $ms ms of CPU, want $status: $(head -c 300 "$tmp/err")"
    elif [ "$ms" -gt 5000 ]; then fail "cablab $*: took $ms ms of CPU"
    elif grep -qE 'Sanitizer|runtime error' "$tmp/err"; then fail "cablab $*: sanitizer: $(head -c 600 "$tmp/err")"
    elif ! has_all "$want"; then fail "cablab $*: message lacks \"$want\": $(head -c 300 "$tmp/err")"
    else echo "ok  $rc  ${ms}ms CPU  $(head -c 200 "$tmp/err")"
    fi
}

for f in tests/hostile/*.lua; do
    read -r _ _ status want <"$f"
    expect "$status" "$want" run "$f"
done

step="$tmp/steps/step.lua"
mkdir -p "$tmp/steps/plugins"
cp tests/hostile/plugins/step_attack.lua "$tmp/steps/plugins/"
printf 'return cablab.scenario { duration = 2, controllers = { "passive", "plugins/step_attack.lua" } }\n' >"$step"
for attack in gc:'__gc finalizers are refused' xpcall:'instruction budget exceeded (2000000 per call' \
    coroutines:"in coroutine." rep:'in string.rep' move:'in table.move' insert:'in table.insert' \
    pattern:'in a pattern match' loop:'instruction budget exceeded (2000000 per call' sort:'in table.sort' \
    strcmp:'step_attack.lua: killed: still running 1.0 s past the time limit of its call'; do
    expect 3 "${attack#*:} && passive from t = 0.000 s" run "$step" --set "step_attack.attack=${attack%%:*}"
done

# Paths: a plugin or a module outside the scenario's folder and the data
# dir, directly, through "..", or through a symbolic link; a FIFO.
mkdir -p "$tmp/tree/sub" "$tmp/outside"
printf 'return cablab.controller { step = function() return 0, 0, 0, 0 end }\n' >"$tmp/outside/away.lua"
printf 'return 1\n' >"$tmp/outside/mod.lua"
ln -s "$tmp/outside/away.lua" "$tmp/tree/link.lua"
ln -s /etc/passwd "$tmp/tree/sub/passwd.lua"
ln -s "$tmp/outside/mod.lua" "$tmp/tree/sub/inside.lua"
mkfifo "$tmp/tree/pipe.lua"
# scn NAME PLUGIN: the scenario s_NAME.lua (a prefix of its own, not to
# write through one of the links above)
scn() { printf 'return cablab.scenario { duration = 2, controllers = { "passive", "%s" } }\n' "$2" >"$tmp/tree/s_$1.lua"; }
allowed='outside the folders a sandboxed script may load files from'
scn abs "$tmp/outside/away.lua"
expect 2 "$allowed" run "$tmp/tree/s_abs.lua"
expect 2 "run with --trust" run "$tmp/tree/s_abs.lua"
scn dotdot "../outside/away.lua"
expect 2 "$allowed" run "$tmp/tree/s_dotdot.lua"
scn link "link.lua"
expect 2 "$allowed" run "$tmp/tree/s_link.lua"
scn fifo "pipe.lua"
expect 2 "pipe.lua: cannot open (not a regular file)" run "$tmp/tree/s_fifo.lua"
printf 'require "sub.passwd"\n' >"$tmp/tree/reqlink.lua"
expect 2 "$allowed" run "$tmp/tree/reqlink.lua"
printf 'require "sub.inside"\n' >"$tmp/tree/reqmod.lua"
expect 2 "$allowed" run "$tmp/tree/reqmod.lua"
printf 'require "pipe"\n' >"$tmp/tree/reqfifo.lua"
expect 2 "cannot open (not a regular file)" run "$tmp/tree/reqfifo.lua"
# what stays allowed: the data dir's plugins, and --trust for the rest
printf 'return cablab.scenario { duration = 2, controllers = { "passive", "plugins/skyhook.lua" } }\n' >"$tmp/tree/sky.lua"
"$cablab" run "$tmp/tree/sky.lua" >/dev/null 2>"$tmp/err" || fail "the data dir's plugins/skyhook.lua: $(cat "$tmp/err")"
"$cablab" run --trust "$tmp/tree/s_abs.lua" >/dev/null 2>"$tmp/err" || fail "--trust loads $tmp/outside/away.lua: $(cat "$tmp/err")"

finish
