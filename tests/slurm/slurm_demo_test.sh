#!/usr/bin/env bash
# A study through a real one-node Slurm cluster and deploy/slurm/vivfarm.sbatch.
#
#   slurm_demo_test.sh VIVFARM_BIN SOURCE_DIR SPEC
#
# 1. starts munged, slurmctld and slurmd on 127.0.0.1 (deploy/slurm/local-cluster.sh);
# 2. creates the study from SPEC, submits it with sbatch (coordinator bound to the
#    interface lo, a VIVFARM_HOST that must be ignored) and, once some but not all
#    cases are recorded, stops it the clean way, `scancel --batch --signal=TERM`
#    (the time limit's path): the workers stop by themselves, srun kills nothing.
#    The job runs encrypted: the script made CURVE keys in a private folder (0700,
#    secret keys 0600), the coordinator admits only its workers' key, and a status
#    client without the job's keys gets no answer; the folder is gone after the job;
# 3. submits a job whose workers are told an endpoint they cannot reach, with a
#    short VIVFARM_JOIN_TIMEOUT: it must stop with exit code 2, naming that endpoint;
# 4. submits the same job again with no VIVFARM_HOST/BIND_ADDR (bind *, `hostname`),
#    which resumes the study and completes it, keeping every outcome the first job
#    recorded (check_kept.py);
# 5. checks the job states, that the workers ran as tasks of a job step, that
#    every case has exactly one outcome, and that the exported front is the
#    brute-force front of the exported results (check_front.py);
# 6. submits it once more: the study is complete, the job ends at once and
#    changes nothing;
# 7. on exit, whatever happened, stops exactly the daemons it started, by PID.
#
# VIVFARM_SLURM_TEST_KEEP=1 keeps its folder (jobs' output, logs, exports).
# Without root, slurm-wlm or munge it fails (exit 1) and says why: a cluster
# test that cannot run is a failure, never a skip.
set -euo pipefail

[ $# -eq 3 ] || { echo "usage: $0 VIVFARM_BIN SOURCE_DIR SPEC" >&2; exit 2; }
bin=$(realpath "$1")
src=$(realpath "$2")
spec=$(realpath "$3")
here=$(dirname "$(realpath "$0")")

# Every wait ends by this bound, well inside the ctest TIMEOUT, so that the
# test always reaches its own clean-up (a ctest timeout kills it outright).
readonly WAIT_BOUND_S=200    # s from the start for both jobs to run

started=$SECONDS
say() { echo "slurm_demo_test [$((SECONDS - started)) s]: $*"; }
fail() { echo "slurm_demo_test: FAIL: $*" >&2; exit 1; }

work=$(mktemp -d /tmp/vivfarm-slurm-test.XXXXXX)
cluster=$work/cluster
db=$work/study.db
# Before any Slurm client runs: without it a client looks the controller up in DNS.
export SLURM_CONF=$cluster/etc/slurm.conf

on_exit() {
  local code=$?
  set +e
  if [ -d "$cluster/run" ]; then
    bash "$src/deploy/slurm/local-cluster.sh" stop "$cluster"
  fi
  if [ $code -ne 0 ]; then
    local f
    for f in "$work"/job-*.out "$work"/vivfarm-*-coordinator.log "$cluster"/log/*; do
      [ -f "$f" ] || continue
      echo "----- $f (last 40 lines)" >&2
      tail -n 40 "$f" >&2
    done
  fi
  if [ -n "${VIVFARM_SLURM_TEST_KEEP:-}" ]; then
    say "kept $work (VIVFARM_SLURM_TEST_KEEP)"
  else
    rm -rf "$work"
  fi
  say "done (exit $code)"
  exit $code
}
trap on_exit EXIT
trap 'fail "interrupted"' INT TERM

[ "$(id -u)" -eq 0 ] || fail "needs root to run slurmd and munged (CI runs as root)"
for tool in munged mungekey slurmctld slurmd sbatch squeue scontrol scancel python3; do
  command -v "$tool" > /dev/null ||
    fail "$tool not found: install slurm-wlm and munge with scripts/install-deps.sh"
done
[ -x "$bin" ] || fail "$bin is not an executable vivfarm"

say "starting the cluster in $cluster"
bash "$src/deploy/slurm/local-cluster.sh" start "$cluster" > /dev/null ||
  fail "the one-node Slurm cluster did not start (logs above)"

"$bin" study create "$spec" --db "$db" > "$work/create.out" || fail "study create failed"
cases=$("$bin" status --db "$db" --json | python3 -c 'import json,sys; print(json.load(sys.stdin)["cases"]["total"])')
tasks=$(scontrol show node localhost | sed -n 's/.*CPUTot=\([0-9]*\).*/\1/p')
{ [ -n "$tasks" ] && [ "$tasks" -ge 1 ]; } || fail "cannot read the node's CPU count"
say "study of $cases cases in $db; $tasks worker tasks per job"

# VIVFARM_HOST and VIVFARM_BIND_ADDR are set per job below; without them the
# coordinator listens on every interface and workers use `hostname`, which
# local-cluster.sh start has checked is in /etc/hosts (127.0.0.1).
unset VIVFARM_HOST VIVFARM_BIND_ADDR VIVFARM_PORT VIVFARM_JOIN_TIMEOUT
export VIVFARM_DB=$db VIVFARM_BIN=$bin VIVFARM_LOG_DIR=$work VIVFARM_KEY_DIR=$work VIVFARM_WORKER_GRACE=10

# submit [VAR=VALUE...]: the study's job, with these settings on top of the environment.
submit() {
  local export=ALL
  [ $# -eq 0 ] || export=$export,$(IFS=,; echo "$*")
  sbatch --parsable --chdir="$work" --ntasks="$tasks" --time=10 --output="$work/job-%j.out" \
    --export="$export" "$src/deploy/slurm/vivfarm.sbatch" | cut -d';' -f1
}

job_field() { scontrol show job "$1" -o 2> /dev/null | tr ' ' '\n' | sed -n "s/^$2=//p"; }

# Waits until job $1 has left the queue; prints its final state.
wait_job() {
  local id=$1 state
  while [ $SECONDS -lt $deadline ]; do
    state=$(job_field "$id" JobState)
    case $state in
      PENDING | RUNNING | CONFIGURING | COMPLETING | SUSPENDED | "") sleep 1 ;;
      *) echo "$state"; return 0 ;;
    esac
  done
  fail "job $id not finished after ${WAIT_BOUND_S} s of test (state $(job_field "$id" JobState))"
}

done_count() {
  "$bin" status --db "$db" --json 2> /dev/null |
    python3 -c 'import json,sys; c=json.load(sys.stdin)["cases"]; print(c["done"] + c["failed"])' ||
    echo 0
}

# First job: stopped part way, as the time limit (--signal=B:TERM@120) or an
# operator's clean stop would. One worker only, so that the study is still far
# from complete when the signal lands. Bound to the interface lo (127.0.0.1):
# the workers must get that address, not VIVFARM_HOST (127.0.0.2 is refused there).
deadline=$((started + WAIT_BOUND_S))
job1=$(submit VIVFARM_WORKERS=1 VIVFARM_BIND_ADDR=lo VIVFARM_HOST=127.0.0.2)
say "submitted job $job1 (1 worker, bound to lo)"
out1=$work/job-$job1.out
# Its script has seen the worker join (the join check) and cases are recorded.
until [ "$(done_count)" -ge 2 ] && grep -q "a worker joined the coordinator" "$out1" 2> /dev/null; do
  [ $SECONDS -lt $deadline ] || fail "job $job1 recorded no results, or saw no worker join, within ${WAIT_BOUND_S} s of test"
  state=$(job_field "$job1" JobState)
  case $state in PENDING | RUNNING | CONFIGURING | "") ;; *) fail "job $job1 ended early ($state)" ;; esac
  sleep 0.2
done
mode=$(stat -c %a "$db.endpoint" 2> /dev/null) || fail "job $job1 wrote no $db.endpoint"
[ "$mode" = 600 ] || fail "$db.endpoint has mode $mode, not 600"
keys1=$work/vivfarm-$job1-keys
mode=$(stat -c %a "$keys1" 2> /dev/null) || fail "job $job1 made no key folder $keys1"
[ "$mode" = 700 ] || fail "$keys1 has mode $mode, not 700"
for f in coordinator.key worker.key; do
  mode=$(stat -c %a "$keys1/$f" 2> /dev/null) || fail "job $job1 has no $keys1/$f"
  [ "$mode" = 600 ] || fail "$keys1/$f has mode $mode, not 600"
done
grep -q "listening on tcp://127\.0\.0\.1:[0-9]* (CURVE, 1 authorized keys)" "$work/vivfarm-$job1-coordinator.log" ||
  fail "job $job1's coordinator does not serve CURVE with its workers' key only"
endpoint1=$(cat "$db.endpoint")
"$bin" status --connect "$endpoint1" --json --timeout 2 > /dev/null 2>&1 &&
  fail "job $job1's coordinator answered a status client without keys"
"$bin" status --connect "$endpoint1" --json --timeout 10 --server-key "$db.server-key" \
  --key "$keys1/worker.key" > /dev/null || fail "job $job1's coordinator did not answer a client with its keys"
scancel --batch --signal=TERM "$job1"
state1=$(wait_job "$job1")
recorded=$(done_count)
say "job $job1 stopped ($state1, exit $(job_field "$job1" ExitCode)) with $recorded of $cases cases recorded"
# The script exits 1 (not complete, resubmit): Slurm calls that FAILED, as at a time limit.
{ [ "$state1" = "FAILED" ] && [ "$(job_field "$job1" ExitCode)" = "1:0" ]; } ||
  fail "job $job1 ended $state1, exit $(job_field "$job1" ExitCode), not FAILED 1:0"
[ "$recorded" -lt "$cases" ] ||
  fail "job $job1 finished the study before it was stopped: nothing left to resume (SPEC too short for this machine)"
grep -q "signal received; stopping" "$out1" || fail "job $job1's script did not see the signal"
grep -q "workers connect to tcp://127\.0\.0\.1:" "$out1" ||
  fail "job $job1 bound to lo did not send the workers to its bound address 127.0.0.1"
grep -q "VIVFARM_HOST=127.0.0.2 ignored" "$out1" || fail "job $job1 did not say VIVFARM_HOST is ignored"
grep -q "a worker joined the coordinator" "$out1" || fail "job $job1 did not see its worker join"
grep -Eq "^ *0: .*worker .*: stopping \(" "$out1" ||
  fail "job $job1's worker did not stop by itself on the step's SIGTERM"
! grep -q "forcing job termination" "$out1" ||
  fail "job $job1: srun killed the workers (forcing job termination) instead of a clean stop"
[ ! -e "$db.endpoint" ] || fail "job $job1 left $db.endpoint behind"
[ ! -e "$keys1" ] || fail "job $job1 left its key folder $keys1 behind"
[ ! -e "$db.server-key" ] || fail "job $job1 left $db.server-key behind"
"$bin" export results --db "$db" -o "$work/results-cancelled.csv" > /dev/null ||
  fail "export results after the cancel failed"

# A job whose workers cannot reach the coordinator (a TCP connect to the
# broadcast address fails in the kernel; nothing leaves the machine) must give
# up after VIVFARM_JOIN_TIMEOUT, with exit code 2, and change nothing.
jobx=$(submit VIVFARM_WORKERS=1 VIVFARM_HOST=255.255.255.255 VIVFARM_JOIN_TIMEOUT=5)
statex=$(wait_job "$jobx")
outx=$work/job-$jobx.out
say "job $jobx (unreachable endpoint) ended $statex, exit $(job_field "$jobx" ExitCode)"
{ [ "$statex" = "FAILED" ] && [ "$(job_field "$jobx" ExitCode)" = "2:0" ]; } ||
  fail "job $jobx with an unreachable endpoint ended $statex, exit $(job_field "$jobx" ExitCode), not FAILED 2:0"
grep -q "no worker joined the coordinator within 5 s" "$outx" || fail "job $jobx did not report that no worker joined"
grep -q "told to connect to tcp://255\.255\.255\.255:" "$outx" || fail "job $jobx did not name the workers' endpoint"
[ "$(done_count)" -eq "$recorded" ] || fail "job $jobx changed the study"

# Second job: the same submission, with the defaults (bind *, `hostname`),
# resumes the study and completes it.
job2=$(submit)
say "submitted job $job2 (resume, default host and bind)"
state2=$(wait_job "$job2")
say "job $job2 ended $state2, exit $(job_field "$job2" ExitCode)"
[ "$state2" = "COMPLETED" ] || fail "job $job2 ended $state2, not COMPLETED"
[ "$(job_field "$job2" ExitCode)" = "0:0" ] || fail "job $job2 exit code $(job_field "$job2" ExitCode)"
out2=$work/job-$job2.out
grep -q "resuming the study in $db" "$out2" || fail "job $job2 did not resume the existing study"
grep -q "study complete" "$out2" || fail "job $job2 did not report the study complete"
# srun --label prefixes each worker task's lines with its task number.
for ((t = 0; t < tasks; t++)); do
  grep -Eq "^ *$t: .*worker .*ready on tcp://$(hostname):" "$out2" ||
    fail "job $job2: no worker ran as task $t of the srun step, connected to tcp://$(hostname):PORT"
done
grep -q "a worker joined the coordinator" "$out2" || fail "job $job2 did not see a worker join"
grep -q "(CURVE, 1 authorized keys)" "$work/vivfarm-$job2-coordinator.log" ||
  fail "job $job2's coordinator, bound to every interface, did not serve CURVE"
# The resumed coordinator starts from what the cancelled job committed.
coordinator_log=$work/vivfarm-$job2-coordinator.log
opened=$(grep -o "($cases cases: [0-9]* done, [0-9]* failed" "$coordinator_log" | head -n 1)
[ -n "$opened" ] || fail "job $job2's coordinator did not report opening a study of $cases cases"
kept=$(echo "$opened" | awk '{print $3 + $5}')
[ "$kept" -eq "$recorded" ] ||
  fail "job $job2's coordinator opened the study with $kept outcomes, $recorded were recorded"

"$bin" status --db "$db" --json > "$work/status.json"
python3 - "$work/status.json" "$cases" <<'EOF' || fail "status after the study: $(cat "$work/status.json")"
import json, sys
s = json.load(open(sys.argv[1]))
c = s["cases"]
assert s["complete"] and c["total"] == int(sys.argv[2]), s
assert c["done"] + c["failed"] == c["total"] and c["pending"] == 0 and c["running"] == 0, s
EOF
"$bin" export results --db "$db" -o "$work/results.csv" > /dev/null || fail "export results failed"
"$bin" export pareto --db "$db" -o "$work/pareto.csv" > /dev/null || fail "export pareto failed"
python3 "$here/check_front.py" "$work/results.csv" "$work/pareto.csv" "$cases" ||
  fail "the exported front or outcomes are wrong (above)"
python3 "$here/check_kept.py" "$work/results-cancelled.csv" "$work/results.csv" ||
  fail "the resume lost, changed or re-ran outcomes recorded before it (above)"

# Last job: nothing is left to run.
job3=$(submit)
state3=$(wait_job "$job3")
say "job $job3 ended $state3, exit $(job_field "$job3" ExitCode)"
[ "$state3" = "COMPLETED" ] || fail "job $job3 on a complete study ended $state3"
grep -q "the study is already complete; nothing to run" "$work/job-$job3.out" ||
  fail "job $job3 did not see that the study is complete"
[ ! -e "$work/vivfarm-$job3-coordinator.log" ] || fail "job $job3 started a coordinator"
"$bin" export results --db "$db" -o "$work/results-again.csv" > /dev/null || fail "export results failed"
cmp -s "$work/results.csv" "$work/results-again.csv" || fail "job $job3 changed the study's results"
say "passed: $cases cases over two jobs ($recorded recorded before the clean stop), one that no worker joined, one idle"
