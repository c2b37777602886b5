#!/usr/bin/env bash
# Tests `runner slurm` against a real Slurm on localhost (one node, this machine):
#   1. a 4-task job array submitted with `runner slurm --submit` gives the same cache and report
#      as a single-process run (wall-clock fields left out);
#   2. one array task killed mid-realization and resubmitted gives the same result again;
#   3. two plain runners started at once on one cache compute each realization once;
#   4. one array task sent SIGTERM mid-realization (as before a preemption) stops cleanly and,
#      requeued with `scontrol requeue`, resumes from its checkpoint: the same result again.
# Installs slurm-wlm and munge with apt when missing (needs root). When the daemons cannot
# start here, it prints why and exits 0 as SKIPPED. Daemons it started are stopped at the end.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$(pwd)

skip() {
    echo "slurm-test: SKIPPED: $*"
    exit 0
}
fail() {
    echo "slurm-test: FAILED: $*" >&2
    exit 1
}
step() { echo "slurm-test: $*"; }

cargo build --release --bin runner >/dev/null 2>&1 || fail "cargo build --release --bin runner"
RUNNER="$ROOT/target/release/runner"

# --- Install ---------------------------------------------------------------------------------
if ! command -v slurmctld >/dev/null || ! command -v munged >/dev/null; then
    [ "$(id -u)" = 0 ] || skip "slurm-wlm/munge are not installed and this is not root"
    command -v apt-get >/dev/null || skip "no apt-get to install slurm-wlm and munge"
    step "installing slurm-wlm and munge"
    export DEBIAN_FRONTEND=noninteractive
    apt-get install -y -q slurm-wlm munge >/tmp/knotflow-slurm-apt.log 2>&1 ||
        { apt-get update -q >>/tmp/knotflow-slurm-apt.log 2>&1 &&
            apt-get install -y -q slurm-wlm munge >>/tmp/knotflow-slurm-apt.log 2>&1; } ||
        skip "apt-get install slurm-wlm munge failed (see /tmp/knotflow-slurm-apt.log)"
fi
[ "$(id -u)" = 0 ] || skip "starting munged, slurmctld and slurmd here needs root"

# --- Configure and start ---------------------------------------------------------------------
T=$(mktemp -d /tmp/knotflow-slurm.XXXXXX)
PIDS=()
cleanup() {
    # Stop only what this script started, by pid.
    for p in "${PIDS[@]}"; do
        kill "$p" 2>/dev/null || true
    done
    sleep 1
    for p in "${PIDS[@]}"; do
        kill -9 "$p" 2>/dev/null || true
    done
    if [ ${#PIDS[@]} -gt 0 ]; then echo "slurm-test: stopped the daemons it started (pids ${PIDS[*]})"; fi
    rm -rf "$T"
}
trap cleanup EXIT

# munged runs as the munge user, with its key, socket and pid in its own folders.
if [ ! -s /etc/munge/munge.key ]; then
    mungekey --create --keyfile=/etc/munge/munge.key 2>/dev/null ||
        dd if=/dev/urandom of=/etc/munge/munge.key bs=1024 count=1 2>/dev/null
    chown munge:munge /etc/munge/munge.key && chmod 400 /etc/munge/munge.key
fi
mkdir -p /run/munge /var/log/munge /var/lib/munge
chown munge:munge /run/munge /var/log/munge /var/lib/munge
MUNGE_SOCKET=/run/munge/munge.socket.2
if ! munge -n -S "$MUNGE_SOCKET" >/dev/null 2>&1; then
    # Its pid file in a folder the munge user may write.
    chmod 755 "$T"
    mkdir -p "$T/munge" && chown munge:munge "$T/munge"
    runuser -u munge -- munged --pid-file="$T/munge/munged.pid" ||
        skip "munged does not start (runuser -u munge -- munged)"
    for _ in $(seq 50); do [ -s "$T/munge/munged.pid" ] && break; sleep 0.1; done
    [ -s "$T/munge/munged.pid" ] || skip "munged wrote no pid file"
    PIDS+=("$(cat "$T/munge/munged.pid")")
fi
munge -n -S "$MUNGE_SOCKET" | unmunge -S "$MUNGE_SOCKET" >/dev/null 2>&1 ||
    skip "munge credentials do not round-trip"

HOST=$(hostname -s)
NODE=$(slurmd -C 2>/dev/null | head -n 1)
[ -n "$NODE" ] || skip "slurmd -C does not describe this node"
CPUS=$(nproc)
mkdir -p "$T/state" "$T/spool" "$T/work"
cat >"$T/slurm.conf" <<EOF
ClusterName=knotflow-ci
SlurmctldHost=$HOST
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
StateSaveLocation=$T/state
SlurmdSpoolDir=$T/spool
SlurmctldPidFile=$T/slurmctld.pid
SlurmdPidFile=$T/slurmd.pid
SlurmctldLogFile=$T/slurmctld.log
SlurmdLogFile=$T/slurmd.log
SlurmctldPort=16817
SlurmdPort=16818
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
ReturnToService=2
SchedulerType=sched/backfill
KillWait=5
$NODE State=UNKNOWN
PartitionName=ci Nodes=$HOST Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF="$T/slurm.conf"
step "starting slurmctld and slurmd ($NODE)"
slurmctld -f "$SLURM_CONF" || skip "slurmctld does not start: $(tail -n 5 "$T/slurmctld.log" 2>/dev/null)"
for _ in $(seq 50); do [ -s "$T/slurmctld.pid" ] && break; sleep 0.1; done
[ -s "$T/slurmctld.pid" ] || skip "slurmctld wrote no pid file: $(tail -n 5 "$T/slurmctld.log" 2>/dev/null)"
PIDS+=("$(cat "$T/slurmctld.pid")")
slurmd -f "$SLURM_CONF" || skip "slurmd does not start: $(tail -n 5 "$T/slurmd.log" 2>/dev/null)"
for _ in $(seq 50); do [ -s "$T/slurmd.pid" ] && break; sleep 0.1; done
[ -s "$T/slurmd.pid" ] || skip "slurmd wrote no pid file: $(tail -n 5 "$T/slurmd.log" 2>/dev/null)"
PIDS+=("$(cat "$T/slurmd.pid")")
ready=""
for _ in $(seq 120); do
    state=$(sinfo -h -n "$HOST" -o %t 2>/dev/null || true)
    case "$state" in idle*|mix*|alloc*) ready=1; break ;; esac
    sleep 0.5
done
[ -n "$ready" ] || skip "node $HOST never became idle (state '${state:-}'): $(tail -n 5 "$T/slurmctld.log")"
step "slurm is up: $(sinfo -h -o '%P %D nodes, %c CPUs, %t')"

# --- The manifest ----------------------------------------------------------------------------
cd "$T/work"
cat >m.yaml <<'EOF'
name: slurmci
title: Slurm CI
scene:
  flow: L7
  length: 1
  points: 32
  contact_force: off
run:
  duration: 4
  transient: 0.5
  realizations: 4
  checkpoint_every: 1
sweep:
  rigidity: [1.0e-3, 1.0e-2, 3.0e-2]
EOF
TEMPLATES="$ROOT/templates"

wait_job() { # job id, limit in seconds
    local t0=$SECONDS
    while [ -n "$(squeue -h -j "$1" -o %i 2>/dev/null)" ]; do
        [ $((SECONDS - t0)) -lt "$2" ] || { scancel "$1" || true; fail "job $1 still running after $2 s"; }
        sleep 0.5
    done
}
hashes() { "$RUNNER" status m.yaml --cache-dir "$1" --hashes | grep -E '^[0-9a-f]{64} '; }
# The report rendered from a copy of the cache whose wall-clock fields (wall seconds and the
# dates at which each realization started and finished) are fixed, so that every other byte of
# it (figures and summary.json included) can be compared.
report_of() {
    rm -rf "$1.nowall" && cp -r "$1" "$1.nowall"
    sed -i -E -e 's/"wall_seconds":[-+0-9.eE]+/"wall_seconds":0.0/' \
        -e 's/"(started|finished)":"[^"]*"/"\1":"2000-01-01T00:00:00Z"/g' "$1.nowall"/*.json
    "$RUNNER" report m.yaml --cache-dir "$1.nowall" --reports-dir "$2" --templates-dir "$TEMPLATES" >/dev/null
    { cat "$2/slurmci.md"; find "$2/slurmci" -type f | sort | xargs cat; }
}

step "single-process reference run"
"$RUNNER" run m.yaml --cache-dir single --no-report --quiet 2>single.log
hashes single >single.hashes
[ "$(wc -l <single.hashes)" = 12 ] || fail "reference: expected 12 realizations"
grep -q ' -$' single.hashes && fail "reference run is incomplete"
report_of single rep-single >single.report

# --- 1. A 4-task array ----------------------------------------------------------------------
step "test 1: runner slurm --shards 4 --submit"
"$RUNNER" slurm m.yaml --shards 4 --cache-dir array --out array.sbatch --submit | tee submit.out
JOB=$(sed -n 's/^submitted job \([0-9]*\)$/\1/p' submit.out)
[ -n "$JOB" ] || fail "no job id from runner slurm --submit"
wait_job "$JOB" 600
hashes array >array.hashes
cmp -s single.hashes array.hashes || { diff single.hashes array.hashes || true; fail "array cache differs from the single run"; }
report_of array rep-array >array.report
cmp -s single.report array.report || { diff single.report array.report | head -20; fail "array report differs"; }
computed=0
for log in results/slurm/logs/slurmci-base-"$JOB"_*.out; do
    c=$(sed -n 's/.*\] computed \([0-9]*\) .*/\1/p' "$log")
    computed=$((computed + ${c:-0}))
done
[ "$computed" = 12 ] || fail "the 4 tasks computed $computed realizations, not 12"
step "test 1 passed: 4 tasks computed $computed realizations; cache and report identical to the single run"
sed -n 's/^\(\[runner\] slurmci (shard .*\)/  \1/p' results/slurm/logs/slurmci-base-"$JOB"_*.out

# --- 2. Kill one task mid-realization, resubmit it -------------------------------------------
step "test 2: kill array task 2 mid-realization, resubmit it"
# Slow samples (a test hook: 150 ms each) so that the kill lands inside a realization.
export KNOTFLOW_TEST_SAMPLE_DELAY_MS=150
"$RUNNER" slurm m.yaml --shards 4 --cache-dir killed --out killed.sbatch --submit | tee submit2.out
JOB2=$(sed -n 's/^submitted job \([0-9]*\)$/\1/p' submit2.out)
[ -n "$JOB2" ] || fail "no job id"
t0=$SECONDS
until [ "$(squeue -h -j "${JOB2}_2" -o %T 2>/dev/null)" = RUNNING ]; do
    [ $((SECONDS - t0)) -lt 300 ] || fail "task 2 never ran"
    sleep 0.2
done
sleep 4 # past the first checkpoints of its first realization
scancel --signal=KILL --full "${JOB2}_2"
wait_job "$JOB2" 600
after_kill=$("$RUNNER" status m.yaml --cache-dir killed | tail -n +2 | grep '^total')
echo "  after the kill: $after_kill"
echo "$after_kill" | grep -q 'total: 12 completed' && fail "the kill did not interrupt task 2"
ls killed/*.ckpt.json >/dev/null 2>&1 || fail "the killed task left no checkpoint"
unset KNOTFLOW_TEST_SAMPLE_DELAY_MS
JOB3=$(sbatch --parsable --array=2 killed.sbatch)
wait_job "$JOB3" 600
grep -h 'resuming' results/slurm/logs/slurmci-base-"$JOB3"_2.out | sed 's/^/  /' || fail "the resubmitted task did not resume from a checkpoint"
hashes killed >killed.hashes
cmp -s single.hashes killed.hashes || { diff single.hashes killed.hashes || true; fail "killed+resubmitted cache differs"; }
report_of killed rep-killed >killed.report
cmp -s single.report killed.report || fail "killed+resubmitted report differs"
step "test 2 passed: after resubmission the cache and report are identical to the single run"

# --- 4. SIGTERM, as before a preemption, then a requeue --------------------------------------
step "test 4: SIGTERM to array task 1 mid-realization, then scontrol requeue"
export KNOTFLOW_TEST_SAMPLE_DELAY_MS=150
"$RUNNER" slurm m.yaml --shards 4 --cache-dir termed --out termed.sbatch --submit | tee submit4.out
JOB4=$(sed -n 's/^submitted job \([0-9]*\)$/\1/p' submit4.out)
[ -n "$JOB4" ] || fail "no job id"
t0=$SECONDS
until [ "$(squeue -h -j "${JOB4}_1" -o %T 2>/dev/null)" = RUNNING ]; do
    [ $((SECONDS - t0)) -lt 300 ] || fail "task 1 never ran"
    sleep 0.2
done
sleep 4 # past the first checkpoints of its first realization
# --full: to every process of the task, as a preemption does. scancel exits non-zero (229
# here) when the signal ends the task; the checks below say whether it stopped cleanly.
scancel --signal=TERM --full "${JOB4}_1" || true
wait_job "$JOB4" 600
log4="results/slurm/logs/slurmci-base-${JOB4}_1.out"
grep -q 'stopping: finished realizations are kept' "$log4" || fail "task 1 did not stop cleanly on SIGTERM: $(tail -n 5 "$log4")"
ls termed/*.lease >/dev/null 2>&1 && fail "the stopped task left its claims"
ls termed/*.ckpt.json >/dev/null 2>&1 || fail "the stopped task left no checkpoint"
unset KNOTFLOW_TEST_SAMPLE_DELAY_MS
scontrol requeue "${JOB4}_1" || fail "scontrol requeue ${JOB4}_1"
sleep 1
wait_job "$JOB4" 600
grep -h 'resuming' "$log4" | sed 's/^/  /' || fail "the requeued task did not resume from a checkpoint"
hashes termed >termed.hashes
cmp -s single.hashes termed.hashes || { diff single.hashes termed.hashes || true; fail "SIGTERM+requeue cache differs"; }
step "test 4 passed: after SIGTERM and requeue the cache is identical to the single run"

# --- 3. Two plain runners on one cache at once -----------------------------------------------
step "test 3: two plain runners started at once on one cache"
export KNOTFLOW_TEST_SAMPLE_DELAY_MS=20
"$RUNNER" run m.yaml --cache-dir shared --jobs 2 --no-report --quiet 2>a.log &
A=$!
"$RUNNER" run m.yaml --cache-dir shared --jobs 2 --no-report --quiet 2>b.log &
B=$!
wait "$A" || fail "runner A: $(cat a.log)"
wait "$B" || fail "runner B: $(cat b.log)"
unset KNOTFLOW_TEST_SAMPLE_DELAY_MS
ca=$(sed -n 's/.*\] computed \([0-9]*\) .*/\1/p' a.log)
cb=$(sed -n 's/.*\] computed \([0-9]*\) .*/\1/p' b.log)
one=$(sed -n 's/.*\] computed \([0-9]*\) .*/\1/p' single.log)
echo "  runner A computed $ca, runner B computed $cb, together $((ca + cb)); one runner alone computed $one"
[ $((ca + cb)) = "$one" ] || fail "two runners computed $((ca + cb)) realizations, one runner $one"
hashes shared >shared.hashes
cmp -s single.hashes shared.hashes || fail "two-runner cache differs"
ls shared | grep -qv '\.json$' && fail "leases or temporary files left: $(ls shared | grep -v '\.json$')"
step "test 3 passed"
step "all Slurm tests passed"
