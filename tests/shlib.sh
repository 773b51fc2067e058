# shlib.sh -- what every shell test of the program starts and ends with.
# Sourced right after `set -u`:  . "$(dirname "$0")/shlib.sh" "$@"
# It takes the program from $1, makes a scratch directory $tmp that goes
# when the test exits, and gives fail (count a failure, say why), expect
# (a refusal as the program must give it) and finish (the one summary
# line, and the exit status the runner reads).
cablab=${1:?usage: $(basename "$0") CABLAB}
tmp=$(mktemp -d "/tmp/cablab-$(basename "$0" .sh)-XXXXXX")
trap 'rm -rf "$tmp"' EXIT
failed=0

fail() { echo "FAIL: $*"; failed=$((failed + 1)); }

# expect STATUS WANT -- ARGS...: cablab ARGS must exit with STATUS, print
# nothing on stdout and one line on stderr holding WANT.
expect() {
    local status=$1 want=$2
    shift 3
    "$cablab" "$@" >"$tmp/out" 2>"$tmp/err" </dev/null
    local rc=$? lines
    lines=$(wc -l <"$tmp/err")
    if [ "$rc" -ne "$status" ]; then fail "cablab $*: exit $rc, want $status: $(cat "$tmp/err")"
    elif [ -s "$tmp/out" ]; then fail "cablab $*: wrote on stdout: $(head -c 200 "$tmp/out")"
    elif [ "$lines" -ne 1 ]; then fail "cablab $*: $lines lines on stderr, want 1: $(cat "$tmp/err")"
    elif ! grep -qF -- "$want" "$tmp/err"; then fail "cablab $*: message lacks \"$want\": $(cat "$tmp/err")"
    else echo "ok  $status  $(cut -c 1-200 "$tmp/err")"
    fi
}

finish() {
    if [ "$failed" -eq 0 ]; then echo "$(basename "$0" .sh): passed"; else echo "$(basename "$0" .sh): $failed failed"; fi
    exit $((failed > 0))
}
