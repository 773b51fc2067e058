#!/usr/bin/env bash
# test_atomic.sh -- an interrupted `cablab run --csv` never leaves half a file:
# SIGINT leaves no out.csv (and no temporary), SIGKILL leaves the previous
# complete out.csv untouched.   usage: test_atomic.sh SOURCE_ROOT CABLAB
set -u
root=$1 cablab=$(realpath "$2")
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
fail=0
check() { if eval "$2"; then echo "  ok: $1"; else echo "  FAILED: $1"; fail=1; fi; }
cd "$root"

# wait until the run is writing its temporary file (at most 10 s)
wait_tmp() {
  for _ in $(seq 100); do
    ls "$dir"/.out.csv.tmp* >/dev/null 2>&1 && [ "$(stat -c %s "$dir"/.out.csv.tmp* | head -1)" -gt 10000 ] && return 0
    sleep 0.1
  done
  return 1
}
run_long() { "$cablab" run scenarios/paper_class_a.lua --csv "$dir/out.csv" --set duration=3600 >/dev/null 2>&1 & pid=$!; }

run_long
check "the long run writes a temporary file" wait_tmp
kill -INT "$pid"; wait "$pid"; status=$?
check "SIGINT ends the run (status $status)" "[ $status -ne 0 ]"
check "SIGINT leaves no out.csv" "[ ! -e '$dir/out.csv' ]"
check "SIGINT removes the temporary file" "! ls '$dir'/.out.csv.tmp* >/dev/null 2>&1"

"$cablab" run scenarios/paper_class_a.lua --csv "$dir/out.csv" --set duration=0.5 --set settle=0 >/dev/null 2>&1
check "a short run writes out.csv" "[ -s '$dir/out.csv' ]"
before=$(sha256sum "$dir/out.csv" | cut -d' ' -f1)
rows=$(wc -l < "$dir/out.csv")
check "the short run's file is complete ($rows lines)" "[ $rows -eq 501 ]"

run_long
check "the second long run writes a temporary file" wait_tmp
kill -KILL "$pid"; wait "$pid" 2>/dev/null
after=$(sha256sum "$dir/out.csv" | cut -d' ' -f1)
check "SIGKILL leaves the previous complete out.csv" "[ '$before' = '$after' ]"
exit $fail
