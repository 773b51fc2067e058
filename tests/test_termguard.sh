#!/usr/bin/env bash
# test_termguard.sh -- no byte a terminal would obey reaches it from a file
# name, an argument or a program's rows: stderr always, and stdout when it
# is a terminal (through script(1)'s pseudo-terminal), carry such bytes as
# Lua escapes ("\27"), while UTF-8 text, tabs and carriage returns pass.
#
# usage: test_termguard.sh CABLAB   (run from the source root)
set -u
. "$(dirname "$0")/shlib.sh" "$@"

esc=$'\e' bel=$'\a'
# no_esc FILE WHAT WANT: FILE holds WANT and no ESC or BEL byte
no_esc() {
    if grep -q "[$esc$bel]" "$1"; then fail "$2: a raw control byte reached the stream: $(cat -v "$1" | head -c 300)"
    elif ! grep -qF -- "$3" "$1"; then fail "$2: \"$3\" missing: $(cat -v "$1" | head -c 300)"
    else echo "ok  $2: $(head -c 160 "$1")"
    fi
}

# file names and arguments in messages on stderr (a file, not a terminal)
"$cablab" merge "$tmp/shard"$'\e]52;c;aGk=\a'".jsonl" >/dev/null 2>"$tmp/err"
no_esc "$tmp/err" "merge of a file named with OSC 52" '\27]52;c;aGk=\7'
"$cablab" $'r\e[2Jun' >/dev/null 2>"$tmp/err"
no_esc "$tmp/err" "an unknown command" 'r\27[2Jun'
"$cablab" run scenarios/paper_class_a.lua $'--x\e[2J' >/dev/null 2>"$tmp/err"
no_esc "$tmp/err" "an unknown option" '--x\27[2J'
"$cablab" plot "$tmp/pièce€.csv" >/dev/null 2>"$tmp/err"
no_esc "$tmp/err" "UTF-8 in a name passes as it is" 'pièce€.csv'

# a program's rows on stdout: a terminal gets them escaped, a pipe as written
printf 'cablab.output{ label = "a\\27[2Jb", x = 1 }\ncablab.run { duration = 0.2, settle = 0 }\n' >"$tmp/prog.lua"
"$cablab" run "$tmp/prog.lua" --out - 2>/dev/null >"$tmp/piped"
if grep -q "a${esc}\[2Jb" "$tmp/piped"; then echo "ok  a pipe gets the rows as written"
else fail "a pipe: the row changed: $(cat -v "$tmp/piped")"; fi
if command -v script >/dev/null; then
    script -qec "$(printf '%q ' "$cablab" run "$tmp/prog.lua" --out -)" /dev/null 2>/dev/null | tr -d '\r' >"$tmp/tty"
    no_esc "$tmp/tty" "a program's CSV rows on a terminal" 'a\27[2Jb,1'
else
    echo "skip: no script(1) for a pseudo-terminal"
fi

finish
