# tui_lib.sh -- helpers for the tmux-driven TUI tests (sourced, not run).
#
# The TUI runs in a detached tmux session on a private server (-L), so the
# tests never touch the user's own tmux sessions.  Screens are read back
# with capture-pane; the program's exit status is written to a file by the
# shell inside the session.
#
# Sourced with the test's arguments, SOURCE_ROOT COMMAND...: sets SRC, TUI
# (the command, e.g. "/path/cablab tui", made absolute since the TUI runs
# in TMP) and TMP (a fresh directory, also the TUI's working directory).

SRC=$1; shift
case $1 in /*) ;; *) p=$PWD/$1; shift; set -- "$p" "$@" ;; esac
TUI="$*"
TMP=$(mktemp -d)

command -v tmux >/dev/null 2>&1 || { echo "SKIP: tmux is not installed (apt-get install tmux)"; exit 77; }

SOCK="cablab-test-$$"
T="tmux -L $SOCK"
FAILS=0
export LANG=C.UTF-8 LC_ALL=C.UTF-8

cleanup() { $T kill-server 2>/dev/null; rm -rf "$TMP"; }
trap cleanup EXIT INT TERM
# A session that idles for the whole test keeps the server up: when the
# TUI's session was the last one, killing it ends the server, and a new
# session started at that moment fails ("server exited unexpectedly").
$T new-session -d -s idle "sleep 600"

ok() { echo "ok: $*"; }
fail() { echo "FAIL: $*"; FAILS=$((FAILS + 1)); }
check() { # check WHAT COMMAND...: runs the command, reports
    what=$1; shift
    if "$@"; then ok "$what"; else fail "$what"; fi
}

# four_lanes SRC: writes $TMP/four.lua, four controllers on a class A road
# (the tests own their scenario, so shipped ones can change freely).
four_lanes() {
    mkdir -p "$TMP/plugins"
    cp "$1/plugins/skyhook.lua" "$TMP/plugins/"
    cat > "$TMP/four.lua" <<'LUA'
return cablab.scenario {
  name = "TUI test: four controllers",
  road = { kind = "iso8608", class = "A", speed = 10, seed = 1 },
  controllers = { "passive", "pid", "fuzzy_pid", "plugins/skyhook.lua" },
}
LUA
}

# scenario_on_a FILE CONTROLLER...: writes $TMP/FILE, a scenario of those
# controllers on the class A road of four.lua.
scenario_on_a() {
    f=$1; shift
    list=$(printf '"%s", ' "$@")
    printf 'return cablab.scenario {\n  road = { kind = "iso8608", class = "A", speed = 10, seed = 1 },\n  controllers = { %s },\n}\n' \
        "${list%, }" > "$TMP/$f"
}

# need WHAT COMMAND...: like check, but nothing after it makes sense without it.
need() {
    check "$@"
    [ "$FAILS" -eq 0 ] || finish
}

# start_tui W H ARGS...: the TUI in a new session W x H, in $TMP, with
# the environment TUI_ENV ("LANG=C") if set.
start_tui() {
    w=$1 h=$2; shift 2
    $T kill-session -t tui 2>/dev/null
    rm -f "$TMP/exit"
    $T new-session -d -s tui -x "$w" -y "$h" -c "$TMP" \
        "env $TUI_ENV $TUI $*; echo EXIT=\$? > '$TMP/exit'; sleep 2"
}

screen() { $T capture-pane -p -t tui 2>/dev/null; }
# The TUI's pid: the child of the shell tmux started in the pane (env
# execs the TUI).
tui_pid() { pgrep -P "$($T display -p -t tui '#{pane_pid}')" | head -1; }
# The pids of the TUI's children (one line each): its simulation child is
# the only one it starts (docs/tui.md).
sim_pids() { pgrep -P "$(tui_pid)"; }
keys() { $T send-keys -t tui "$@"; }

# wait_for PATTERN [SECONDS]: until the screen matches (grep -E); 1 on timeout.
wait_for() {
    n=$(( ${2:-5} * 10 ))
    while [ "$n" -gt 0 ]; do
        screen | grep -Eq -- "$1" && return 0
        sleep 0.1
        n=$((n - 1))
    done
    return 1
}

# wait_gone PATTERN [SECONDS]: until the screen no longer matches.
wait_gone() {
    n=$(( ${2:-5} * 10 ))
    while [ "$n" -gt 0 ]; do
        screen | grep -Eq -- "$1" || return 0
        sleep 0.1
        n=$((n - 1))
    done
    return 1
}

# until_true SECONDS COMMAND...: until the command succeeds; 1 on timeout.
until_true() {
    n=$(( $1 * 10 )); shift
    while [ "$n" -gt 0 ]; do
        "$@" && return 0
        sleep 0.1
        n=$((n - 1))
    done
    return 1
}

# The simulated time on the status line ("t 12.34 s").
sim_t() { screen | head -1 | sed -n 's/.* t \([0-9.]*\) s .*/\1/p'; }
# 0 if $1 < $2 (numbers).
less() { awk -v a="$1" -v b="$2" 'BEGIN { exit !(a + 0 < b + 0) }'; }
# until_t T [SECONDS]: until the status line shows a simulated time past T
# (default 20 s); 1 on timeout.
until_t() {
    n=$(( ${2:-20} * 10 ))
    while [ "$n" -gt 0 ]; do
        t=$(sim_t)
        [ -n "$t" ] && less "$1" "$t" && return 0
        sleep 0.1
        n=$((n - 1))
    done
    return 1
}

# steady: the simulated time on the status line stays the same for 0.3 s.
steady() { a=$(sim_t); sleep 0.3; [ -n "$a" ] && [ "$a" = "$(sim_t)" ]; }
# pause: Space, then until PAUSED shows and the simulated time stands
# still (the simulation may finish the tick it is in, and its snapshot
# reach the screen after the status line says PAUSED); 1 if not in 5 s.
pause() { keys Space; wait_for "PAUSED" 5 && until_true 5 steady; }

# wait_exit [SECONDS]: until the TUI has exited; prints its EXIT= line.
wait_exit() {
    n=$(( ${1:-5} * 10 ))
    while [ "$n" -gt 0 ] && [ ! -s "$TMP/exit" ]; do sleep 0.1; n=$((n - 1)); done
    cat "$TMP/exit" 2>/dev/null
}

finish() {
    if [ "$FAILS" -gt 0 ]; then
        echo "$FAILS check(s) failed; last screen:"
        screen
        exit 1
    fi
    echo "all checks passed"
    exit 0
}
