#!/usr/bin/env bash
# test_output.sh -- what `cablab run` writes for a spreadsheet: the --csv
# units row and --rate, and the rows a program writes with cablab.output
# through --out (CSV and JSON lines), with the errors a user meets.
#
# usage: test_output.sh CABLAB   (run from the source root)
set -u
. "$(dirname "$0")/shlib.sh" "$@"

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

# --out: a program's cablab.output rows
cat >"$tmp/prog.lua" <<'LUA'
for i, speed in ipairs { 10, 20 } do
  local r = cablab.run(cablab.scenario { duration = 2, settle = 0.5, road = { speed = speed } })
  cablab.output { speed = speed, heave = r.passive.rms.heave, name = 'a, "b"', ok = i == 1 }
end
LUA
"$cablab" run "$tmp/prog.lua" --out "$tmp/rows.csv" 2>"$tmp/err" || fail "--out csv exits $?: $(cat "$tmp/err")"
if sed -n 1p "$tmp/rows.csv" | grep -qx 'heave,name,ok,speed' &&
    sed -n 2p "$tmp/rows.csv" | grep -qE '^[0-9.]+,"a, ""b""",true,10$' &&
    sed -n 3p "$tmp/rows.csv" | grep -qE '^[0-9.]+,"a, ""b""",false,20$' && [ "$(wc -l <"$tmp/rows.csv")" -eq 3 ]; then
    ok "--out rows.csv: sorted header, quoted strings, booleans"
else fail "--out rows.csv: $(cat "$tmp/rows.csv")"
fi
"$cablab" run "$tmp/prog.lua" --out "$tmp/rows.jsonl" 2>"$tmp/err" || fail "--out jsonl exits $?: $(cat "$tmp/err")"
if python3 -c '
import json, sys
rows = [json.loads(l) for l in open(sys.argv[1])]
assert [r["speed"] for r in rows] == [10, 20] and rows[0]["name"] == "a, \"b\"" and rows[0]["ok"] is True
assert all(r["heave"] > 0 for r in rows) and len(rows) == 2
' "$tmp/rows.jsonl"; then ok "--out rows.jsonl: two JSON lines"
else fail "--out rows.jsonl: $(cat "$tmp/rows.jsonl")"
fi
"$cablab" run "$tmp/prog.lua" --out - 2>/dev/null | head -1 | grep -qx 'heave,name,ok,speed' && ok "--out -: CSV on stdout" ||
    fail "--out - gives no CSV on stdout"
"$cablab" run lua/lab_skyhook_sweep.lua --out "$tmp/sweep.csv" >/dev/null 2>&1
[ "$(sed -n 1p "$tmp/sweep.csv" | cut -d, -f1)" = c_sky ] && [ "$(wc -l <"$tmp/sweep.csv")" -eq 6 ] &&
    ok "lab_skyhook_sweep --out: 5 rows" || fail "lab_skyhook_sweep --out: $(cat "$tmp/sweep.csv")"

printf 'cablab.run(cablab.scenario { duration = 2, settle = 0.5 })\ncablab.output { a = 1 }\n' >"$tmp/noout.lua"
refused 2 "noout.lua:2: cablab.output: no file to write to: pass --out FILE" run "$tmp/noout.lua"
printf 'cablab.run(cablab.scenario { duration = 2, settle = 0.5 })\ncablab.output { a = 1, b = 2 }\ncablab.output { a = 1, c = 2 }\n' >"$tmp/keys.lua"
refused 3 'keys.lua:3: cablab.output: row 2 lacks "b", which the first row (the CSV header) has' \
    run "$tmp/keys.lua" --out "$tmp/res.csv"
printf 'cablab.run(cablab.scenario { duration = 2, settle = 0.5 })\ncablab.output { a = {} }\n' >"$tmp/nested.lua"
refused 3 "cablab.output: a is a table: a row holds numbers, strings and booleans" run "$tmp/nested.lua" --out "$tmp/res.jsonl"
refused 2 "--out $tmp/res.txt: the name says the format" run "$tmp/prog.lua" --out "$tmp/res.txt"
refused 2 "is a scenario table: --out takes the rows a program writes" run "${short[@]}" --out "$tmp/res.csv"

finish
