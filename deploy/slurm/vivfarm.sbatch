#!/usr/bin/env bash
# One vivfarm study as one Slurm job: the coordinator runs in this batch
# script (on the job's first node, in the background), and one worker per
# allocated task runs as a task of one `srun --exact` job step. The study
# database stays on the path given by VIVFARM_DB; submitting the same job
# again resumes the study where it stopped. Guide: deploy/slurm/README.md.
#
#   VIVFARM_DB=$PWD/p1.db VIVFARM_SPEC=examples/studies/p1.toml \
#     sbatch --job-name=vivfarm-p1 --dependency=singleton -p PARTITION -n 64 \
#     deploy/slurm/vivfarm.sbatch
#
# Clean stop: scancel --batch --signal=TERM JOBID (the time limit's path);
# plain scancel JOBID is the hard stop (srun SIGKILLs the workers).
#
# The #SBATCH lines are defaults; options given to sbatch override them.
#SBATCH --job-name=vivfarm
#SBATCH --ntasks=4
#SBATCH --cpus-per-task=1
#SBATCH --time=04:00:00
#SBATCH --output=vivfarm-%j.out
#SBATCH --signal=B:TERM@120
#
# Environment (the submit environment reaches the job; sbatch --export=ALL):
#   VIVFARM_DB          study database (required); a relative path is taken from
#                       the submit folder. Must be reachable from the job's first node;
#                       while the job runs, open it on that node only (README.md).
#   VIVFARM_SPEC        study spec; the study is created from it when VIVFARM_DB is missing
#   VIVFARM_BIN         the vivfarm program (default: `vivfarm` on PATH, else
#                       build/bin/vivfarm under the submit folder)
#   VIVFARM_HOST        address workers use to reach the coordinator when it listens on
#                       every interface (default: `hostname` of the first node); with one
#                       interface bound the workers get that interface's address instead
#   VIVFARM_BIND_ADDR   interface the coordinator listens on (default: * = all), an
#                       interface name (e.g. ib0) or one of the node's addresses
#   VIVFARM_PORT        TCP port of the coordinator (default: * = a free port)
#   VIVFARM_TOKEN       the secret the job's workers present (default: 128 random bits
#                       drawn for the job; docs/protocol.md, "Token")
#   VIVFARM_KEY_DIR     where the job makes its private folder of CURVE keys (default: the
#                       submit folder; every node of the job must see it)
#   VIVFARM_AUTHORIZED_KEYS  a file of more public keys the coordinator admits (yours, to
#                       watch it with `vivfarm status --connect` from another host)
#   VIVFARM_INSECURE    1: no keys, clear text on the network (--insecure); default 0
#   VIVFARM_WORKERS     worker tasks (default: SLURM_NTASKS)
#   VIVFARM_JOBS        solver threads per worker (default: SLURM_CPUS_PER_TASK, else 1)
#   VIVFARM_LOG_DIR     folder of the coordinator's log (default: the submit folder)
#   VIVFARM_LOG_LEVEL   trace, debug, info, warn, error (default: info)
#   VIVFARM_COORDINATOR_ARGS  more options for `vivfarm coordinator`, e.g. "--case-wall-limit 600"
#   VIVFARM_WORKER_GRACE      s the workers get to leave by themselves once the study
#                             is complete, before they are stopped (default: 30)
#   VIVFARM_WORKER_RESTARTS   times the worker step is started again when it ends while
#                             cases remain (default: 2)
#   VIVFARM_JOIN_TIMEOUT      s for a first worker to join the coordinator, else the job
#                             stops with exit code 2 (default: 120; 0 = no check)
#
# Exit code: 0 the study is complete (with its baseline and a design done); 1 it is not
# (stopped, time limit, failure: submit the same job again to resume it), or it is complete
# but its baseline or every design failed; 2 bad settings.
set -uo pipefail

readonly STARTUP_BOUND_S=60   # s for the coordinator to be listening
readonly STOP_BOUND_S=20      # s for a process to leave after SIGTERM, before SIGKILL
readonly POLL_S=1             # s between looks at the coordinator and the workers
readonly JOIN_POLL_S=2        # s between asks of the coordinator whether a worker joined

say() { echo "vivfarm.sbatch: $*"; }
fail() { say "$1" >&2; exit "${2:-1}"; }

submit_dir=${SLURM_SUBMIT_DIR:-$PWD}
job_id=${SLURM_JOB_ID:-local$$}

[ -n "${VIVFARM_DB:-}" ] || fail "set VIVFARM_DB to the study database (see deploy/slurm/README.md)" 2
case $VIVFARM_DB in /*) db=$VIVFARM_DB ;; *) db=$submit_dir/$VIVFARM_DB ;; esac

if [ -n "${VIVFARM_BIN:-}" ]; then
  bin=$VIVFARM_BIN
elif command -v vivfarm > /dev/null; then
  bin=$(command -v vivfarm)
else
  bin=$submit_dir/build/bin/vivfarm
fi
[ -x "$bin" ] || fail "vivfarm program $bin: not found or not executable; set VIVFARM_BIN" 2

host=${VIVFARM_HOST:-$(hostname)}
bind_addr=${VIVFARM_BIND_ADDR:-*}
port=${VIVFARM_PORT:-*}
workers=${VIVFARM_WORKERS:-${SLURM_NTASKS:-1}}
cpus_per_task=${SLURM_CPUS_PER_TASK:-1}
jobs=${VIVFARM_JOBS:-$cpus_per_task}
log_dir=${VIVFARM_LOG_DIR:-$submit_dir}
log_level=${VIVFARM_LOG_LEVEL:-info}
key_dir=${VIVFARM_KEY_DIR:-$submit_dir}/vivfarm-$job_id-keys
server_key_file=$db.server-key     # the coordinator's public key, for `vivfarm status --connect`
# A whole number, read in base 10 (a leading 0 must not make it octal).
whole() {
  case $2 in '' | *[!0-9]*) fail "$1=$2: not a whole number" 2 ;; esac
  echo $((10#$2))
}
grace_s=$(whole VIVFARM_WORKER_GRACE "${VIVFARM_WORKER_GRACE:-30}") || exit 2
restarts_left=$(whole VIVFARM_WORKER_RESTARTS "${VIVFARM_WORKER_RESTARTS:-2}") || exit 2
join_bound_s=$(whole VIVFARM_JOIN_TIMEOUT "${VIVFARM_JOIN_TIMEOUT:-120}") || exit 2
read -r -a coordinator_extra <<< "${VIVFARM_COORDINATOR_ARGS:-}"
coordinator_log=$log_dir/vivfarm-$job_id-coordinator.log
bound_file=$db.bound-$job_id       # the coordinator writes the endpoint it bound here
endpoint_file=$db.endpoint         # what workers and `vivfarm status --connect` use
step_name=vivfarm-workers

coordinator_pid=""
workers_pid=""
stopping=0

study_complete() {
  "$bin" status --db "$db" --json 2> /dev/null | grep -q '"complete": true'
}

# A complete study can be compared: its baseline is done, and at least one design (as
# `vivfarm run` requires for exit 0).
study_comparable() {
  local live done_cases
  live=$("$bin" status --db "$db" --json 2> /dev/null) || return 1
  case $live in *'"baseline_done": true'*) ;; *) return 1 ;; esac
  done_cases=$(printf '%s\n' "$live" | grep -o '"done": [0-9]*' | head -n 1 | grep -o '[0-9]*$')
  [ "${done_cases:-0}" -ge 2 ]
}

# Exit code of a complete study: 0, or 1 when its baseline or every design failed.
finish_complete() {
  if study_comparable; then
    say "$1; export with: vivfarm export pareto --db $db -o front.csv"
    exit 0
  fi
  say "$1, but its baseline or every design failed, so no design can be measured against it
(vivfarm status --db $db lists the failures)" >&2
  exit 1
}

running() { [ -n "$1" ] && kill -0 "$1" 2> /dev/null; }

# SIGTERM, then SIGKILL after STOP_BOUND_S.
stop_pid() {
  local pid=$1 name=$2 waited=0
  running "$pid" || return 0
  kill -TERM "$pid" 2> /dev/null
  while running "$pid" && [ $waited -lt $((STOP_BOUND_S * 5)) ]; do
    sleep 0.2
    waited=$((waited + 1))
  done
  if running "$pid"; then
    say "$name (pid $pid) still there after ${STOP_BOUND_S} s; SIGKILL"
    kill -KILL "$pid" 2> /dev/null
  fi
  wait "$pid" 2> /dev/null
}

# srun turns a SIGTERM of its own into SIGKILL for its tasks; scancel of the
# step hands the workers the SIGTERM itself, on which they stop cleanly.
stop_workers() {
  running "$workers_pid" || return 0
  local steps waited=0
  steps=$(squeue -h -s -j "${SLURM_JOB_ID:-0}" -o "%i %j" 2> /dev/null |
    awk -v name="$step_name" '$2 == name {print $1}')
  if [ -n "$steps" ]; then
    # shellcheck disable=SC2086
    scancel --signal=TERM $steps 2> /dev/null
    while running "$workers_pid" && [ $waited -lt $((STOP_BOUND_S * 5)) ]; do
      sleep 0.2
      waited=$((waited + 1))
    done
  fi
  stop_pid "$workers_pid" "worker step"
}

# shellcheck disable=SC2317  # run by the EXIT trap
on_exit() {
  stop_workers
  stop_pid "$coordinator_pid" "coordinator"
  rm -f "$bound_file"
  if [ -f "$endpoint_file" ] && [ "$(cat "$endpoint_file" 2> /dev/null)" = "${worker_endpoint:-}" ]; then
    rm -f "$endpoint_file"
    [ -z "${made_keys:-}" ] || rm -f "$server_key_file"
  fi
  [ -z "${made_keys:-}" ] || rm -rf "$key_dir"
}
trap on_exit EXIT
# scancel --batch --signal=TERM, or the time limit coming (--signal=B:TERM@120):
# stop cleanly; a resubmission resumes the study. (A plain scancel also lands
# here, but Slurm has already sent every process of the job its SIGTERM.)
trap 'stopping=1; say "signal received; stopping (submit the same job again to resume)"' TERM INT

say "job $job_id on $(hostname): study $db, $workers workers x $jobs solver threads"
say "vivfarm: $bin ($("$bin" --version 2>&1))"

if [ ! -f "$db" ]; then
  [ -n "${VIVFARM_SPEC:-}" ] || fail "$db does not exist; set VIVFARM_SPEC to create it" 2
  case $VIVFARM_SPEC in /*) spec=$VIVFARM_SPEC ;; *) spec=$submit_dir/$VIVFARM_SPEC ;; esac
  "$bin" --log-level "$log_level" study create "$spec" --db "$db" || fail "cannot create the study from $spec" 2
else
  say "resuming the study in $db (its recorded outcomes are kept)"
fi
"$bin" status --db "$db" || fail "cannot read the study in $db"
if study_complete; then
  finish_complete "the study is already complete; nothing to run"
fi

mkdir -p "$log_dir"
rm -f "$bound_file"
# The job's token (docs/protocol.md, "Token"): only the job's own workers get cases. It
# reaches the coordinator and the worker step through the environment, never a command line.
if [ -z "${VIVFARM_TOKEN:-}" ]; then
  VIVFARM_TOKEN=$(od -An -N16 -tx1 /dev/urandom | tr -d ' \n') || fail "cannot draw a token from /dev/urandom"
fi
export VIVFARM_TOKEN
# The job's CURVE keys (docs/protocol.md, "Keys"): the traffic is encrypted and the
# coordinator admits only the keys it lists, the job's own workers' (one pair they share)
# and VIVFARM_AUTHORIZED_KEYS. The secret keys live in a folder only this user can open,
# on a file system the workers' nodes see, removed when the job ends.
curve_server=()
curve_client=()
case ${VIVFARM_INSECURE:-0} in
  1)
    say "VIVFARM_INSECURE=1: no keys; cases and results cross the network in clear text"
    curve_server=(--insecure) ;;
  0)
    rm -rf "$key_dir"
    (umask 077 && mkdir -p "$key_dir") || fail "cannot make the job's key folder $key_dir"
    made_keys=1
    chmod 700 "$key_dir"
    for pair in coordinator worker; do
      "$bin" keys new "$key_dir/$pair" > /dev/null ||
        fail "cannot make the job's CURVE keys in $key_dir (VIVFARM_INSECURE=1 runs without them)"
    done
    (umask 077 && cp "$key_dir/worker.pub" "$key_dir/authorized_keys") || fail "cannot write $key_dir/authorized_keys"
    if [ -n "${VIVFARM_AUTHORIZED_KEYS:-}" ]; then
      cat "$VIVFARM_AUTHORIZED_KEYS" >> "$key_dir/authorized_keys" ||
        fail "cannot read VIVFARM_AUTHORIZED_KEYS=$VIVFARM_AUTHORIZED_KEYS" 2
    fi
    curve_server=(--key "$key_dir/coordinator.key" --authorized-keys "$key_dir/authorized_keys")
    curve_client=(--server-key "$key_dir/coordinator.pub" --key "$key_dir/worker.key")
    say "CURVE keys of the job in $key_dir" ;;
  *) fail "VIVFARM_INSECURE=$VIVFARM_INSECURE: 0 or 1" 2 ;;
esac
"$bin" --log-level "$log_level" coordinator --db "$db" --bind "tcp://$bind_addr:$port" \
  --exit-when-done --endpoint-file "$bound_file" ${curve_server[@]+"${curve_server[@]}"} \
  ${coordinator_extra[@]+"${coordinator_extra[@]}"} < /dev/null >> "$coordinator_log" 2>&1 &
coordinator_pid=$!
say "coordinator pid $coordinator_pid, log $coordinator_log"

waited=0
until [ -s "$bound_file" ]; do
  running "$coordinator_pid" || { tail -n 20 "$coordinator_log" >&2; fail "the coordinator exited before listening"; }
  [ $stopping -eq 0 ] || exit 1
  [ $waited -lt $((STARTUP_BOUND_S * 10)) ] || fail "the coordinator is not listening after ${STARTUP_BOUND_S} s"
  sleep 0.1
  waited=$((waited + 1))
done
bound=$(cat "$bound_file")        # tcp://ADDRESS:PORT, the address resolved from bind_addr
bound_port=${bound##*:}
bound_host=${bound#tcp://}
bound_host=${bound_host%:*}
case $bound_host in
  0.0.0.0 | '*' | '[::]')
    # Every interface: the workers need a name or address of this node.
    worker_endpoint=tcp://$host:$bound_port
    status_endpoint=tcp://127.0.0.1:$bound_port
    join_hint="the compute nodes cannot resolve $host, or it leads them to no address of
$(hostname) they reach (set VIVFARM_HOST to one that does, or VIVFARM_BIND_ADDR to the interface they share);" ;;
  *)
    # One interface (VIVFARM_BIND_ADDR=ib0, or an address): only its address answers.
    [ -z "${VIVFARM_HOST:-}" ] || [ "$VIVFARM_HOST" = "$bound_host" ] ||
      say "VIVFARM_HOST=$VIVFARM_HOST ignored: the coordinator listens on $bound_host only"
    worker_endpoint=tcp://$bound_host:$bound_port
    status_endpoint=$worker_endpoint
    join_hint="the interface VIVFARM_BIND_ADDR=$bind_addr ($bound_host) is not reachable from
the compute nodes (pick the interface of the network they share);" ;;
esac
# 0600: the port is no secret (it is in the logs), but there is no need to publish it.
(umask 077 && rm -f "$endpoint_file" && echo "$worker_endpoint" > "$endpoint_file")
if [ -n "${made_keys:-}" ]; then
  (umask 077 && rm -f "$server_key_file" && cp "$key_dir/coordinator.pub" "$server_key_file")
fi
say "coordinator listening on $bound; workers connect to $worker_endpoint"

start_workers() {
  # Slurm 22.05's srun does not take --cpus-per-task from the allocation: pass it.
  srun --ntasks="$workers" --cpus-per-task="$cpus_per_task" --exact --label --kill-on-bad-exit=0 --export=ALL \
    --job-name="$step_name" \
    "$bin" --log-level "$log_level" worker --connect "$worker_endpoint" --jobs "$jobs" --until-done \
    ${curve_client[@]+"${curve_client[@]}"} < /dev/null &
  workers_pid=$!
  say "worker step started (srun pid $workers_pid)"
}
start_workers

# A worker that cannot reach the coordinator retries for ever: make sure one joins.
workers_joined() {
  local live
  live=$("$bin" status --connect "$status_endpoint" --json --timeout 5 ${curve_client[@]+"${curve_client[@]}"} \
    2> /dev/null) || return 1
  case $live in *'"workers_alive": '[1-9]*) return 0 ;; *) return 1 ;; esac
}
no_worker_joined() {
  say "no worker joined the coordinator within ${join_bound_s} s; stopping (exit 2).
The workers were told to connect to $worker_endpoint; their lines above show their attempts.
Likely causes: $join_hint
or a firewall blocks TCP port $bound_port between the nodes (set VIVFARM_PORT to an allowed port).
See deploy/slurm/README.md, Environment." >&2
  stop_workers
  workers_pid=""
  stop_pid "$coordinator_pid" "coordinator"
  coordinator_pid=""
  exit 2
}
joined=0
[ "$join_bound_s" -gt 0 ] || joined=1
join_deadline=$((SECONDS + join_bound_s))
next_join_poll=$SECONDS

# The coordinator leaves by itself once every case has an outcome
# (--exit-when-done); the workers leave once it tells them so (--until-done).
while running "$coordinator_pid" && [ $stopping -eq 0 ]; do
  if [ $joined -eq 0 ] && [ $SECONDS -ge $next_join_poll ]; then
    if workers_joined; then
      joined=1
      say "a worker joined the coordinator at $worker_endpoint"
    elif [ $SECONDS -ge $join_deadline ]; then
      [ $stopping -ne 0 ] || no_worker_joined
    else
      next_join_poll=$((SECONDS + JOIN_POLL_S))
    fi
  fi
  if ! running "$workers_pid"; then
    wait "$workers_pid" 2> /dev/null
    code=$?
    if study_complete; then
      :  # the coordinator is on its way out
    elif [ "$restarts_left" -gt 0 ]; then
      restarts_left=$((restarts_left - 1))
      say "the worker step ended (code $code) with cases left; starting it again"
      start_workers
    else
      say "the worker step ended (code $code) with cases left and no restarts left"
      break
    fi
  fi
  sleep "$POLL_S" & wait $!
done

if [ $stopping -eq 0 ] && ! running "$coordinator_pid"; then
  wait "$coordinator_pid"
  code=$?
  coordinator_pid=""
  [ $code -eq 0 ] || say "the coordinator failed (code $code); see $coordinator_log"
  waited=0
  while running "$workers_pid" && [ $waited -lt $((grace_s * 5)) ]; do
    sleep 0.2
    waited=$((waited + 1))
  done
fi
stop_workers
workers_pid=""
stop_pid "$coordinator_pid" "coordinator"
coordinator_pid=""

"$bin" status --db "$db"
if study_complete; then
  finish_complete "study complete"
fi
say "the study is not complete; submit the same job again to resume it"
exit 1
