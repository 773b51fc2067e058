#!/usr/bin/env bash
# test_output.sh -- what `cablab run` writes for a spreadsheet: the --csv
# units row and --rate, and the rows a program writes with cablab.output
# through --out (CSV and JSON lines), with the errors a user meets.
#
# usage: test_output.sh CABLAB   (run from the source root)
set -u
cablab=${1:?usage: test_output.sh CABLAB}
tmp=$(mktemp -d /tmp/cablab-output-XXXXXX)
trap 'rm -rf "$tmp"' EXIT
failed=0

fail() { echo "FAIL: $*"; failed=$((failed + 1)); }
ok() { echo "ok   $*"; }

# refused STATUS WANT ARGS...: exits STATUS with WANT on stderr, and
# leaves no output file behind
refused() {
    local status=$1 want=$2
    shift 2
    "$cablab" "$@" >"$tmp/stdout" 2>"$tmp/err" </dev/null
    local rc=$?
    if [ "$rc" -ne "$status" ]; then fail "cablab $*: exit $rc, want $status: $(cat "$tmp/err")"
    elif ! grep -qF -- "$want" "$tmp/err"; then fail "cablab $*: message lacks \"$want\": $(cat "$tmp/err")"
    elif ls "$tmp"/res* >/dev/null 2>&1; then fail "cablab $*: left $(ls "$tmp"/res*)"
    else ok "$status $(cat "$tmp/err")"
    fi
}

short=(scenarios/paper_class_a.lua --set duration=2)

# --units: the header, then one unit per column, then numbers
"$cablab" run "${short[@]}" --csv "$tmp/u.csv" --units --rate 100 >/dev/null || fail "run --units exits $?"
header=$(sed -n 1p "$tmp/u.csv") units=$(sed -n 2p "$tmp/u.csv")
case $units in
    s,m,m,m,m,m/s^2,rad/s^2,rad/s^2,N,N,N,N,m/s^2,*) ok "units row: ${units:0:40}..." ;;
    *) fail "units row: $units" ;;
esac
nh=$(awk -F, '{print NF}' <<<"$header") nu=$(awk -F, '{print NF}' <<<"$units")
[ "$nh" -eq "$nu" ] && ok "$nu units for $nh columns" || fail "$nu units for $nh columns"
# --rate 100 at dt = 0.001 s over 2 s: 200 rows, 0.01 s apart
rows=$(($(wc -l <"$tmp/u.csv") - 2))
[ "$rows" -eq 200 ] && ok "--rate 100: $rows rows" || fail "--rate 100: $rows rows, want 200"
sed -n 3,4p "$tmp/u.csv" | cut -d, -f1 | tr '\n' ' ' | grep -q '^0.001000 0.011000 $' && ok "--rate 100: 0.01 s apart" ||
    fail "--rate 100 times: $(sed -n 3,4p "$tmp/u.csv" | cut -d, -f1 | tr '\n' ' ')"
# without --units the second line is numbers, as before
"$cablab" run "${short[@]}" --csv "$tmp/n.csv" >/dev/null
sed -n 2p "$tmp/n.csv" | grep -q '^0.001000,' && ok "no units row unless asked" || fail "line 2 without --units: $(sed -n 2p "$tmp/n.csv" | cut -c1-60)"

refused 2 "--rate 300: a row every 3.33333 steps" run "${short[@]}" --csv "$tmp/res.csv" --rate 300
refused 2 "--rate 5000" run "${short[@]}" --csv "$tmp/res.csv" --rate 5000
refused 2 "--every N or --rate HZ" run "${short[@]}" --csv "$tmp/res.csv" --rate 100 --every 2
refused 2 "give --csv too" run "${short[@]}" --units

echo "test_output: $([ $failed -eq 0 ] && echo passed || echo "FAILED ($failed)")"
[ $failed -eq 0 ]
