#!/usr/bin/env bash
# test_slurm.sh -- the Slurm job array of docs/batch.md ("A Slurm job
# array"), run as written on a real one-node cluster that the test starts
# and stops itself: munged, slurmctld and slurmd (Debian's munge and
# slurm-wlm) with a slurm.conf, key, ports, state and logs of their own in
# a scratch directory, so nothing of the machine's own Slurm or munge is
# read or touched.
#
# The recipe is read from the docs and scaled down only where the test
# machine requires it: 4 array tasks of 1 CPU instead of 100 of 4, and a
# study of 12 variants (3 classes x 2 speeds x 2 seeds) of 2 s instead of
# 300 of 30 s.  Then:
#   - the CSV the dependent merge job writes is byte for byte that of the
#     same study run with -j 2 and merged;
#   - with array task 2 made to fail (the binary it runs exits 1, as a
#     node that dies), the merge job's message names that shard's variants
#     as missing, each with its settings.
#
# Skips (77) when slurmctld is not installed; installs nothing.  Run from
# the source root; usage: test_slurm.sh CABLAB
set -u
. "$(dirname "$0")/shlib.sh" "$@"

command -v slurmctld >/dev/null || { echo "SKIP: no slurmctld (apt-get install slurm-wlm munge)"; exit 77; }
cablab=$(realpath "$cablab")
src=$PWD
# How long the jobs of one round may take [s]: twelve 2 s runs on two CPUs
# take about 10 s; this is a backstop for a cluster that never runs them.
JOBS_S=300

cluster=$tmp/cluster
mkdir -p "$cluster/state" "$cluster/spool"
chmod 711 "$tmp" "$cluster"     # munged wants its socket's directories searchable by all
stop_cluster() {
    scancel --user="$(id -un)" 2>/dev/null
    local f pid n
    for f in slurmd slurmctld munged; do
        [ -s "$cluster/$f.pid" ] || continue
        pid=$(cat "$cluster/$f.pid")
        kill "$pid" 2>/dev/null
        n=100
        while kill -0 "$pid" 2>/dev/null && [ "$n" -gt 0 ]; do sleep 0.1; n=$((n - 1)); done
    done
}
trap 'stop_cluster; rm -rf "$tmp"' EXIT

# Two free ports for slurmctld and slurmd (none of a system Slurm's).
read -r ctld_port slurmd_port < <(python3 -c 'import socket
s = [socket.socket() for _ in range(2)]
for x in s: x.bind(("127.0.0.1", 0))
print(*(x.getsockname()[1] for x in s))')
me=$(id -un)
cat > "$cluster/slurm.conf" <<EOF
ClusterName=cablabtest
SlurmctldHost=localhost(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=$me
SlurmdUser=$me
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$cluster/munge.sock
StateSaveLocation=$cluster/state
SlurmdSpoolDir=$cluster/spool
SlurmctldPidFile=$cluster/slurmctld.pid
SlurmdPidFile=$cluster/slurmd.pid
SlurmctldLogFile=$cluster/slurmctld.log
SlurmdLogFile=$cluster/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/builtin
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
ReturnToService=2
SlurmdParameters=config_overrides
NodeName=localhost NodeAddr=127.0.0.1 CPUs=2 State=UNKNOWN
PartitionName=test Nodes=localhost Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF=$cluster/slurm.conf

dd if=/dev/urandom of="$cluster/munge.key" bs=1024 count=1 status=none && chmod 400 "$cluster/munge.key"
munged --key-file="$cluster/munge.key" --socket="$cluster/munge.sock" --pid-file="$cluster/munged.pid" \
    --log-file="$cluster/munged.log" --seed-file="$cluster/munged.seed" ||
    { fail "munged does not start: $(tail -n 5 "$cluster/munged.log" 2>/dev/null)"; finish; }
slurmctld -f "$SLURM_CONF" && slurmd -f "$SLURM_CONF" -N localhost ||
    { fail "the Slurm daemons do not start"; finish; }
n=300
until [ "$(sinfo -h -o %T 2>/dev/null)" = idle ] || [ "$n" -eq 0 ]; do sleep 0.1; n=$((n - 1)); done
[ "$n" -gt 0 ] || { fail "the node is not idle after 30 s: $(sinfo 2>&1; tail -n 5 "$cluster"/slurm*.log)"; finish; }
echo "ok  a one-node cluster: $(sinfo -h -o '%P %D node, %c CPUs, %T')"

# The recipe from the docs: study.sbatch, and the commands that submit it.
block() {  # block N: the Nth ``` block after the line "`study.sbatch`:"
    awk -v want="$1" 'found && /^```/ { n++; if (n == 2 * want) exit; next }
                      found && n == 2 * want - 1 { print }
                      /^`study.sbatch`:$/ { found = 1 }' "$src/docs/batch.md"
}
block 1 > "$tmp/study.sbatch.doc"
block 2 > "$tmp/submit.sh"
grep -q "^sbatch --dependency=afterany" "$tmp/submit.sh" || fail "docs/batch.md: no submit commands after study.sbatch"
# scale REGEX REPLACEMENT: in study.sbatch, each substitution must match once
cp "$tmp/study.sbatch.doc" "$tmp/study.sbatch"
scale() {
    grep -qE -- "$1" "$tmp/study.sbatch" || fail "docs/batch.md's study.sbatch has no /$1/ to scale down"
    sed -i -E "s|$1|$2|" "$tmp/study.sbatch"
}
scale '--array=1-100$' '--array=1-4'
scale '--cpus-per-task=4$' '--cpus-per-task=1'
scale '--sweep road.class=A,B,C --sweep road.speed=5:25:5 --seeds 20' \
      '--sweep road.class=A,B,C --sweep road.speed=5:10:5 --seeds 2 --set duration=2'
scale '"\$SLURM_ARRAY_TASK_ID/100"' '"$SLURM_ARRAY_TASK_ID/4"'
diff "$tmp/study.sbatch.doc" "$tmp/study.sbatch" | sed -n 's/^> /    scaled: /p'

# The reference: the same study on this machine, -j 2.
study=$(sed -n 's|^\./build/src/app/cablab run \(.*\) \\$|\1|p' "$tmp/study.sbatch")
study="$study $(sed -n 's|^ *\(--sweep .*\) \\$|\1|p' "$tmp/study.sbatch")"
# shellcheck disable=SC2086  # the study is words
"$cablab" run $study -j 2 --jsonl > "$tmp/ref.jsonl" || fail "the -j 2 run of $study"
"$cablab" merge "$tmp/ref.jsonl" --csv > "$tmp/ref.csv" || fail "merging the -j 2 run"
nvar=$(wc -l < "$tmp/ref.jsonl")
[ "$nvar" -eq 12 ] || fail "the scaled study has $nvar variants, want 12"

# round DIR: DIR/build/src/app/cablab made by the caller, a submit
# directory as the docs assume one (that binary, scenarios/), the recipe
# submitted as written, and the wait until the cluster has no jobs left.
round() {
    local dir=$1 n=$((JOBS_S * 2))
    ln -s "$src/scenarios" "$dir/scenarios"
    cp "$tmp/study.sbatch" "$dir/study.sbatch"
    (cd "$dir" && sh "$tmp/submit.sh") > "$dir/submitted" 2>&1 || fail "the submit commands: $(cat "$dir/submitted")"
    while [ -n "$(squeue -h 2>/dev/null)" ] && [ "$n" -gt 0 ]; do sleep 0.5; n=$((n - 1)); done
    [ "$n" -gt 0 ] || fail "jobs still queued after $JOBS_S s: $(squeue)"
}

# 1. every task runs: the merged CSV is the -j 2 run's
mkdir -p "$tmp/all/build/src/app"
ln -s "$cablab" "$tmp/all/build/src/app/cablab"
round "$tmp/all"
shards=$(ls "$tmp/all/shards" 2>/dev/null | wc -l)
[ "$shards" -eq 4 ] || fail "$shards shard files, want 4"
if [ -s "$tmp/all/study.csv" ] && cmp -s "$tmp/all/study.csv" "$tmp/ref.csv"; then
    echo "ok  the array's merged CSV is byte for byte the -j 2 run's ($(wc -l < "$tmp/ref.csv") lines)"
else
    fail "the array's study.csv differs from the -j 2 run's: $(diff "$tmp/all/study.csv" "$tmp/ref.csv" | head -n 5;
          cat "$tmp/all"/slurm-*.out "$tmp/all"/logs/* 2>/dev/null | head -n 10)"
fi

# 2. array task 2 fails: merge names its shard's variants (v mod 4 = 1) as missing
mkdir -p "$tmp/fail/build/src/app"
cat > "$tmp/fail/build/src/app/cablab" <<EOF
#!/bin/sh
# array task 2 dies before it writes a line, as on a node that goes down
[ "\${SLURM_ARRAY_TASK_ID:-}" = 2 ] && exit 1
exec "$cablab" "\$@"
EOF
chmod +x "$tmp/fail/build/src/app/cablab"
round "$tmp/fail"
msg=$(cat "$tmp/fail"/slurm-*.out 2>/dev/null)
missing=$(python3 -c 'import json, sys
for line in open(sys.argv[1]):
    v = json.loads(line)["variant"]
    if v["index"] % 4 == 1: print(" ".join("%s=%s" % kv for kv in v["settings"].items()))' "$tmp/ref.jsonl")
before=$failed
echo "$msg" | grep -q "3 of 12 variants are missing" || fail "merge does not say 3 of 12 are missing: $msg"
while read -r name; do
    echo "$msg" | grep -qF -- "$name" || fail "merge's message does not name $name: $msg"
done <<< "$missing"
[ -s "$tmp/fail/study.csv" ] && fail "a merge with variants missing wrote a table"
[ "$failed" -eq "$before" ] && echo "ok  task 2 failed, merge names its variants: $(echo "$msg" | grep -m1 'missing')"

finish
