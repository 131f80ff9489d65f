#!/usr/bin/env bash
# The matrix on a real Slurm: a private one-node cluster (scripts/slurm-local.sh) under a
# temporary folder, stopped even when the test fails.
#  1. The smoke matrix, submitted, ends with every run complete (`status` exits 0), the
#     verdicts of a local `all` byte for byte (but for the results folder's path) and every
#     time series bitwise; submitting again submits nothing.
#  2. A task told to stop as at its time limit (SIGTERM to its batch shell, as
#     --signal=B:TERM does) checkpoints, requeues itself, resumes, and ends with the time
#     series of an uninterrupted run.
# Every run on one thread, as a fixed thread count is what makes runs bitwise reproducible.
# Usage: test_slurm_cluster.sh SPA_VALIDATE SOURCE_DIR
set -euo pipefail
cli=$1
src=$2
tmp=$(mktemp -d /tmp/spa_slurm_test.XXXXXX)
chmod 755 "$tmp"  # the cluster's munge user must reach its folder inside
cleanup() {
  "$src/scripts/slurm-local.sh" stop "$tmp/cluster" || true
  rm -rf "$tmp"
}
trap cleanup EXIT
# On failure the task logs and what the controller said of the stopped array's job go to
# stderr before cleanup deletes them: they found why a requeued task once left the queue
# without a second segment (below, at StartTime).
# The daemons' lines come first: CI keeps the head and the tail of a long output.
fail() {
  echo "FAIL: $*" >&2
  if [ -n "${array:-}" ]; then
    echo "==> slurmctld.log and slurmd.log, job $array" >&2
    grep -hE "JobId=${array}[_ :(]|${array}_0|[Jj]ob ${array} " "$tmp"/cluster/log/slurm{ctld,d}.log | tail -n 40 >&2 || true
  fi
  for log in "$tmp"/*/slurm/*.log; do
    [ -f "$log" ] && { echo "==> $log" >&2; tail -n 30 "$log" >&2; }
  done
  exit 1
}
# Polls `$1` (a shell condition) once a second for up to $2 s.
wait_until() {
  for _ in $(seq "$2"); do eval "$1" && return 0; sleep 1; done
  squeue || true
  fail "not within $2 s: $1"
}

"$src/scripts/slurm-local.sh" start "$tmp/cluster" >/dev/null
export SLURM_CONF=$tmp/cluster/slurm.conf
cd "$tmp"

# 1. The smoke matrix through Slurm against the same matrix run here.
OMP_NUM_THREADS=1 "$cli" all --preset smoke --out local >local.log 2>&1 || fail "local all: $(tail -5 local.log)"
"$cli" submit --engine slurm --preset smoke --out cluster --cpus-per-task 1 >submit.log || fail "submit: $(cat submit.log)"
grep -q "submitted the report" submit.log || fail "no report job: $(cat submit.log)"
wait_until '[ -z "$(squeue -h)" ]' 300
"$cli" status cluster >status.log || fail "status after the queue drained: $(cat status.log)"
diff <(sed '/"results":/d' local/report/verdicts.json) <(sed '/"results":/d' cluster/report/verdicts.json) ||
  fail "the verdicts of the cluster differ from the local ones"
for f in $(cd local && ls ./*/*/timeseries.csv); do cmp "local/$f" "cluster/$f" || fail "$f differs"; done
"$cli" submit --engine slurm --preset smoke --out cluster --cpus-per-task 1 >again.log
grep -q "nothing to submit" again.log || fail "a complete matrix was submitted again: $(cat again.log)"

# 2. A task stopped at its "time limit" requeues and resumes to the uninterrupted outputs.
"$cli" submit --engine slurm --preset smoke --scenarios group_d_dry --magnifications 1 --set run.t_end=0.4 \
  --out stopped --cpus-per-task 1 >submit2.log || fail "submit: $(cat submit2.log)"
array=$(awk '$1 == "m1_1h" {print $2}' stopped/slurm/jobs)
wait_until 'ls stopped/beds/*.ckpt >/dev/null 2>&1' 120  # past the pour, which is not checkpointed
sleep 1
scancel --batch --signal=TERM "${array}_0"
wait_until 'grep -q requeueing stopped/slurm/m1_1h_0.log' 60
# status shows the checkpoint and the task waiting in the queue again, with Slurm's reason
# (and exits 1: the run is not finished).
wait_until '! "$cli" status stopped >status1.log && grep -q "partial (.*) \[${array}_0 PENDING (.*)\]" status1.log' 30
# A requeued task waits about two minutes before it is eligible again; not in a test. Not
# "now" either: slurmd refuses a launch credential of the job's id issued in the second
# it revoked the last one or before (whole seconds, `ctime <= revoked`), logs "already
# killed, do not launch batch job", and the task leaves the queue without a second segment
# (3 of 8 trials). The revoke comes before the requeue, and this update after it.
wait_until 'scontrol update jobid="${array}_0" StartTime=now+2 2>/dev/null' 30
wait_until '[ -z "$(squeue -h)" ]' 300
"$cli" status stopped >status2.log || fail "status of the stopped matrix: $(cat status2.log)"
grep -q "complete (resumed)" stopped/slurm/m1_1h_0.log || fail "the task did not resume: $(cat stopped/slurm/m1_1h_0.log)"
grep -q '"resumed": true' stopped/group_d_dry/spa_m1_seed1/meta.json || fail "meta.json does not say resumed"
OMP_NUM_THREADS=1 "$cli" run group_d_dry --m 1 --preset smoke --set run.t_end=0.4 --grid-m 1 --out straight >straight.log
cmp stopped/group_d_dry/spa_m1_seed1/timeseries.csv straight/group_d_dry/spa_m1_seed1/timeseries.csv ||
  fail "the resumed run differs from an uninterrupted one"
# 3. What the node has bounds what a task asks for: the default -c (16) is capped at the
#    node's CPUs and said so, a -c no node has is refused, and a task that waits says why.
cpus=$(nproc)
"$cli" submit --engine slurm --preset smoke --scenarios group_d_dry --magnifications 1 --out capped --dry-run >capped.log ||
  fail "submit with the default -c: $(cat capped.log)"
grep -q "^#SBATCH --cpus-per-task=$cpus\$" capped.log || fail "-c not capped at the node's $cpus CPUs: $(cat capped.log)"
grep -q "note: -c of the m = 1 tasks is $cpus, not the default 16" capped.log || fail "the cap is not said: $(cat capped.log)"
grep -q "^#SBATCH --mem=[0-9]*M\$" capped.log || fail "no --mem: $(cat capped.log)"
rc=0
"$cli" submit --engine slurm --preset smoke --out refused --cpus-per-task 4096 --dry-run >refused.log 2>&1 || rc=$?
[ "$rc" = 2 ] && grep -q "has $cpus CPUs (sinfo), so such a task could never start" refused.log ||
  fail "an explicit -c beyond the node was not refused (exit $rc): $(cat refused.log)"
"$cli" submit --engine slurm --preset smoke --scenarios group_d_dry --magnifications 6 --seeds 1 --out held \
  --cpus-per-task 1 --sbatch-line=--hold >held.log || fail "submit held: $(cat held.log)"
wait_until '! "$cli" status held >held_status.log && grep -q "PENDING (JobHeldUser)" held_status.log' 30
scancel $(awk '{print $2}' held/slurm/jobs)
echo "PASS: the smoke matrix on Slurm equals the local one; a stopped task requeued, resumed and matched;"
echo "      -c and --mem fit the node, and a waiting task says why"
