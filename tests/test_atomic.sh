#!/usr/bin/env bash
# test_atomic.sh -- `cablab run --csv` never leaves half a file or a stray
# temporary, and never replaces what is not a regular file:
#   - SIGINT leaves no out.csv and nothing else; SIGKILL leaves the previous
#     complete out.csv and nothing beside it (O_TMPFILE);
#   - with the named temporary file (CABLAB_AFILE=rename, the fall-back where
#     O_TMPFILE is missing) SIGINT, SIGTERM, SIGHUP and SIGQUIT remove it;
#   - an existing file keeps its mode, a symbolic link stays a link;
#   - a FIFO is written into and stays a FIFO; `--csv -` writes to stdout;
#   - a device that fails the write (a scratch /dev/full made with mknod,
#     when we may) gives exit 2 with its name and stays a device.
# usage: test_atomic.sh SOURCE_ROOT CABLAB
set -u
ulimit -c 0     # SIGQUIT below would dump core
# job control: without it a script's background jobs ignore SIGINT and
# SIGQUIT, and cablab keeps a signal it finds ignored ignored (nohup)
set -m
root=$1 cablab=$(realpath "$2")
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
fail=0
check() { if eval "$2"; then echo "  ok: $1"; else echo "  FAILED: $1"; fail=1; fi; }
cd "$root"
short() { "$cablab" run scenarios/paper_class_a.lua --set duration=2 "$@"; }
# a run at dt 1 ms writes 1000 rows a second after the header
rows2=2001

# Wait until process $pid has more than 10 kB open for writing in $dir
# (whether the file has a name or not), at most 10 s.
wait_writing() {
  for _ in $(seq 100); do
    for fd in /proc/"$pid"/fd/*; do
      case $(readlink "$fd" 2>/dev/null) in
        "$dir"/*) [ "$(stat -L -c %s "$fd" 2>/dev/null || echo 0)" -gt 10000 ] && return 0 ;;
      esac
    done
    sleep 0.1
  done
  return 1
}
run_long() { "$cablab" run scenarios/paper_class_a.lua --csv "$dir/out.csv" --set duration=3600 >/dev/null 2>&1 & pid=$!; }
entries() { ls -A "$dir" | tr '\n' ' '; }

run_long
check "the long run writes" wait_writing
named=$(ls -A "$dir")
kill -INT "$pid"; wait "$pid"; status=$?
check "SIGINT ends the run (status $status)" "[ $status -ne 0 ]"
check "SIGINT leaves nothing in the directory ($(entries))" "[ -z \"\$(ls -A '$dir')\" ]"

short --csv "$dir/out.csv" --set settle=0 >/dev/null 2>&1
check "a short run writes out.csv" "[ -s '$dir/out.csv' ]"
before=$(sha256sum "$dir/out.csv" | cut -d' ' -f1)
rows=$(wc -l < "$dir/out.csv")
check "the short run's file is complete ($rows lines)" "[ $rows -eq $rows2 ]"

run_long
check "the second long run writes" wait_writing
kill -KILL "$pid"; wait "$pid" 2>/dev/null
after=$(sha256sum "$dir/out.csv" | cut -d' ' -f1)
check "SIGKILL leaves the previous complete out.csv" "[ '$before' = '$after' ]"
# the supervised child of a contained run dies with its parent (its death
# signal), so nothing keeps simulating, and writing, after a SIGKILL
sleep 1
check "SIGKILL leaves no run behind" "! pgrep -f -- '--csv $dir/out.csv' >/dev/null"
if [ -z "$named" ]; then
  check "SIGKILL leaves no temporary file ($(entries))" "[ \"\$(ls -A '$dir')\" = out.csv ]"
else
  echo "  skipped: no O_TMPFILE here (the run wrote $named), SIGKILL may leave it"
  rm -f "$dir"/.out.csv.tmp*
fi

# true when process $2 ignores signal $1: one it was started with ignored
# (as under nohup), which cablab rightly keeps ignored, so that there is
# nothing to test for that signal here
ignores() {
  local mask bit
  mask=$(awk '/^SigIgn:/ { print $2 }' /proc/"$2"/status 2>/dev/null || echo 0)
  bit=$(( $(kill -l "$1") - 1 ))
  [ $(( (16#$mask >> bit) & 1 )) -eq 1 ]
}

# the named temporary file, as where O_TMPFILE is missing
for sig in INT TERM HUP QUIT; do
  CABLAB_AFILE=rename "$cablab" run scenarios/paper_class_a.lua --csv "$dir/out.csv" --set duration=3600 >/dev/null 2>&1 & pid=$!
  check "CABLAB_AFILE=rename: the run writes a named temporary file" \
    "wait_writing && ls '$dir'/.out.csv.tmp* >/dev/null 2>&1"
  if ignores "$sig" "$pid"; then
    echo "  skipped: SIG$sig was ignored when this test started (nohup?), and cablab keeps it so"
    kill -KILL "$pid"; wait "$pid" 2>/dev/null
    rm -f "$dir"/.out.csv.tmp*
    continue
  fi
  kill -"$sig" "$pid"; wait "$pid" 2>/dev/null
  check "SIG$sig removes it, out.csv unchanged ($(entries))" \
    "[ \"\$(ls -A '$dir')\" = out.csv ] && [ \"\$(sha256sum < '$dir/out.csv' | cut -d' ' -f1)\" = '$before' ]"
done

for kind in tmpfile rename; do
  f=$dir/mode-$kind.csv
  echo old > "$f"; chmod 600 "$f"
  CABLAB_AFILE=$kind short --csv "$f" >/dev/null 2>&1
  check "$kind: an existing 0600 file stays 0600 ($(stat -c %a "$f"))" \
    "[ \$(stat -c %a '$f') = 600 ] && [ \$(wc -l < '$f') -eq $rows2 ]"
done

ln -s mode-tmpfile.csv "$dir/link.csv"
echo old > "$dir/mode-tmpfile.csv"
short --csv "$dir/link.csv" >/dev/null 2>&1
check "a symbolic link stays a link, and its file is written" \
  "[ -L '$dir/link.csv' ] && [ \$(wc -l < '$dir/mode-tmpfile.csv') -eq $rows2 ]"

mkfifo "$dir/fifo"
wc -l < "$dir/fifo" > "$dir/fifo-lines" & reader=$!
short --csv "$dir/fifo" >/dev/null 2>&1; status=$?
wait "$reader"
check "--csv FIFO: exit 0 (status $status)" "[ $status -eq 0 ]"
check "--csv FIFO: the reader got the CSV ($(cat "$dir/fifo-lines") lines)" "[ \$(cat '$dir/fifo-lines') -eq $rows2 ]"
check "--csv FIFO: it is still a FIFO" "[ -p '$dir/fifo' ]"

short --csv - > "$dir/stdout" 2>/dev/null; status=$?
check "--csv -: exit 0 (status $status)" "[ $status -eq 0 ]"
check "--csv -: stdout starts with the CSV header" "head -1 '$dir/stdout' | grep -q '^t,q1,q2,q3,q4,'"
check "--csv -: and holds every row" \
  "[ \$(head -$rows2 '$dir/stdout' | tail -n +2 | grep -c '^[0-9]') -eq $((rows2 - 1)) ]"

mkdir "$dir/adir"
short --csv "$dir/adir" >/dev/null 2>"$dir/err"; status=$?
check "--csv DIRECTORY: exit 2 naming it (status $status: $(cat "$dir/err"))" \
  "[ $status -eq 2 ] && grep -q adir '$dir/err' && [ -d '$dir/adir' ]"

if mknod "$dir/full" c 1 7 2>/dev/null; then
  short --csv "$dir/full" >/dev/null 2>"$dir/err"; status=$?
  check "--csv a full device: exit 2 naming it (status $status: $(cat "$dir/err"))" \
    "[ $status -eq 2 ] && grep -q '$dir/full' '$dir/err'"
  check "--csv a full device: it is still a character device" "[ -c '$dir/full' ]"
else
  echo "  skipped: mknod not permitted, no scratch /dev/full"
fi
exit $fail
