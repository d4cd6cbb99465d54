#!/usr/bin/env bash
# A real one-node Slurm cluster on this machine, for trying and testing
# deploy/slurm/vivfarm.sbatch: munged, slurmctld and slurmd, all in the
# foreground of their own processes, on 127.0.0.1 only, with every file
# (config, munge key and socket, state, spool, logs) under one folder.
#
#   local-cluster.sh start DIR   # DIR is created (mode 0700) if missing
#   local-cluster.sh stop DIR    # cancels its jobs, stops exactly the PIDs it started
#   local-cluster.sh status DIR  # which of its daemons are alive
#   local-cluster.sh env DIR     # prints `export SLURM_CONF=...` for eval
#
# Needs root and Debian's slurm-wlm and munge (scripts/install-deps.sh). No
# systemd is used or needed. Every Slurm client command here runs with
# SLURM_CONF exported: without it (and without /etc/slurm/slurm.conf) the
# clients look the controller up in DNS, a query that would leave the machine.
# See deploy/slurm/README.md.
set -euo pipefail

readonly DAEMONS=(munged slurmctld slurmd)   # start order; stopped in reverse
readonly READY_BOUND_S=60     # s for the node to come up idle
readonly STOP_BOUND_S=15      # s for a daemon to leave after SIGTERM, before SIGKILL
readonly JOBS_BOUND_S=30      # s for cancelled jobs to leave the queue

die() { echo "local-cluster: $*" >&2; exit 1; }
log() { echo "local-cluster: $*" >&2; }

usage() {
  sed -n '6,10p' "$0" | sed 's/^# \{0,1\}//' >&2
  exit 2
}

# Field 22 of /proc/PID/stat (start time in clock ticks): with the PID it
# names one process, so a recycled PID is never mistaken for a daemon.
start_time_of() {
  local stat
  stat=$(cat "/proc/$1/stat" 2>/dev/null) || return 1
  stat=${stat##*) }   # the command name may hold spaces; fields after it do not
  set -- $stat
  echo "${20}"
}

pid_file() { echo "$DIR/run/$1.pid"; }

# Prints the recorded PID of daemon $1 when that very process is alive.
alive_pid() {
  local file pid started now
  file=$(pid_file "$1")
  [ -f "$file" ] || return 1
  read -r pid started < "$file" || return 1
  now=$(start_time_of "$pid") || return 1
  [ "$now" = "$started" ] || return 1
  echo "$pid"
}

record_pid() {
  local started
  started=$(start_time_of "$2") || die "$1 (pid $2) exited at once; see $DIR/log/$1.out"
  echo "$2 $started" > "$(pid_file "$1")"
}

free_port() {
  python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'
}

write_config() {
  local ctld_port slurmd_port cpus
  ctld_port=$(free_port)
  slurmd_port=$(free_port)
  while [ "$slurmd_port" = "$ctld_port" ]; do slurmd_port=$(free_port); done
  cpus=${VIVFARM_SLURM_CPUS:-$(nproc)}
  # The node is called localhost, reached at 127.0.0.1, and slurmd is started
  # with -N localhost. NoInAddrAny / NoCtldInAddrAny: the daemons and srun
  # listen on 127.0.0.1 (the address their names resolve to in /etc/hosts), not
  # on every interface.
  cat > "$DIR/etc/slurm.conf" <<EOF
# Written by deploy/slurm/local-cluster.sh; every path lives under $DIR.
ClusterName=vivfarmlocal
SlurmctldHost=localhost(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$DIR/munge/munge.socket
MailProg=/bin/true
MpiDefault=none
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
JobAcctGatherType=jobacct_gather/none
StateSaveLocation=$DIR/state
SlurmdSpoolDir=$DIR/spool
SlurmctldPidFile=$DIR/run/slurmctld.daemon.pid
SlurmdPidFile=$DIR/run/slurmd.daemon.pid
SlurmctldLogFile=$DIR/log/slurmctld.log
SlurmdLogFile=$DIR/log/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
PlugStackConfig=$DIR/etc/plugstack.conf
SlurmctldTimeout=30
SlurmdTimeout=30
InactiveLimit=0
CommunicationParameters=NoInAddrAny,NoCtldInAddrAny
KillWait=10
MinJobAge=300
NodeName=localhost NodeAddr=127.0.0.1 CPUs=$cpus State=UNKNOWN
PartitionName=local Nodes=localhost Default=YES MaxTime=INFINITE State=UP
EOF
  : > "$DIR/etc/plugstack.conf"
}

# Starts "$@" in the background, output to its log, and records its PID.
start_daemon() {
  local name=$1
  shift
  "$@" < /dev/null > "$DIR/log/$name.out" 2>&1 &
  local pid=$!
  sleep 0.2
  record_pid "$name" "$pid"
  log "$name running, pid $pid"
}

tail_logs() {
  local f
  for f in "$DIR"/log/*; do
    [ -f "$f" ] || continue
    echo "----- $f (last 20 lines)" >&2
    tail -n 20 "$f" >&2
  done
}

wait_for_idle() {
  local state="" d
  local deadline=$((SECONDS + READY_BOUND_S))
  while [ $SECONDS -lt $deadline ]; do
    for d in "${DAEMONS[@]}"; do
      alive_pid "$d" > /dev/null || { tail_logs; die "$d exited during start-up"; }
    done
    state=$(sinfo -h -o %t 2>/dev/null || true)
    if [ "$state" = "idle" ]; then
      log "node localhost idle; export SLURM_CONF=$SLURM_CONF"
      return 0
    fi
    sleep 0.5
  done
  tail_logs
  die "the node did not become idle within ${READY_BOUND_S} s (last state: '${state}')"
}

cmd_start() {
  [ "$(id -u)" -eq 0 ] || die "needs root (slurmd runs jobs as their users)"
  local tool
  for tool in munged mungekey slurmctld slurmd sinfo sbatch srun squeue scancel python3; do
    command -v "$tool" > /dev/null ||
      die "$tool not found: install slurm-wlm and munge (scripts/install-deps.sh)"
  done
  # srun and sbatch resolve the machine's own name; from /etc/hosts that stays
  # on the machine, from DNS it would not.
  getent -s files hosts "$(hostname)" > /dev/null ||
    die "this machine's name '$(hostname)' is not in /etc/hosts, so Slurm's clients would ask DNS for it; add a line '127.0.0.1 $(hostname)' to /etc/hosts"
  local d
  for d in "${DAEMONS[@]}"; do
    if pid=$(alive_pid "$d"); then
      # A second slurmd on the same config kills the first one.
      die "$d of $DIR already runs (pid $pid); stop it first"
    fi
  done
  mkdir -p "$DIR"
  chmod 0700 "$DIR"
  mkdir -p "$DIR"/{etc,munge,state,spool,log,run}
  chmod 0700 "$DIR/munge"
  export SLURM_CONF=$DIR/etc/slurm.conf
  write_config

  [ -f "$DIR/munge/munge.key" ] || mungekey --create --keyfile="$DIR/munge/munge.key" --bits=1024
  chmod 0600 "$DIR/munge/munge.key"
  start_daemon munged munged -F --force \
    --socket="$DIR/munge/munge.socket" --key-file="$DIR/munge/munge.key" \
    --pid-file="$DIR/run/munged.daemon.pid" --log-file="$DIR/log/munged.log" \
    --seed-file="$DIR/munge/munged.seed" --origin=127.0.0.1
  local deadline=$((SECONDS + 10))
  until [ -S "$DIR/munge/munge.socket" ]; do
    alive_pid munged > /dev/null || { tail_logs; die "munged exited during start-up"; }
    [ $SECONDS -lt $deadline ] || { tail_logs; die "munged made no socket within 10 s"; }
    sleep 0.1
  done
  start_daemon slurmctld slurmctld -D -f "$SLURM_CONF"
  start_daemon slurmd slurmd -D -N localhost -f "$SLURM_CONF"
  wait_for_idle
  echo "export SLURM_CONF=$SLURM_CONF"
}

cancel_jobs() {
  alive_pid slurmctld > /dev/null || return 0
  local jobs
  jobs=$(squeue -h -o %i 2>/dev/null || true)
  [ -n "$jobs" ] || return 0
  log "cancelling jobs: $(echo $jobs)"
  # shellcheck disable=SC2086
  scancel $jobs 2>/dev/null || true
  local deadline=$((SECONDS + JOBS_BOUND_S))
  while [ $SECONDS -lt $deadline ]; do
    jobs=$(squeue -h -o %i 2>/dev/null || true)
    [ -n "$jobs" ] || return 0
    sleep 0.5
  done
  log "jobs still listed after ${JOBS_BOUND_S} s: $(echo $jobs)"
}

stop_daemon() {
  local name=$1 pid
  pid=$(alive_pid "$name") || { rm -f "$(pid_file "$name")"; return 0; }
  kill -TERM "$pid" 2>/dev/null || true
  local deadline=$((SECONDS + STOP_BOUND_S))
  while [ $SECONDS -lt $deadline ] && alive_pid "$name" > /dev/null; do sleep 0.2; done
  if alive_pid "$name" > /dev/null; then
    log "$name (pid $pid) still there after ${STOP_BOUND_S} s; SIGKILL"
    kill -KILL "$pid" 2>/dev/null || true
    while alive_pid "$name" > /dev/null; do sleep 0.1; done
  fi
  rm -f "$(pid_file "$name")"
  log "$name (pid $pid) stopped"
}

cmd_stop() {
  [ -d "$DIR/run" ] || die "$DIR holds no cluster"
  export SLURM_CONF=$DIR/etc/slurm.conf
  cancel_jobs
  local i
  for ((i = ${#DAEMONS[@]} - 1; i >= 0; i--)); do stop_daemon "${DAEMONS[$i]}"; done
}

cmd_status() {
  local d pid down=0
  for d in "${DAEMONS[@]}"; do
    if pid=$(alive_pid "$d"); then echo "$d running (pid $pid)"; else echo "$d stopped"; down=1; fi
  done
  return $down
}

[ $# -eq 2 ] || usage
DIR=$(realpath -m "$2")
case "$1" in
  start) cmd_start ;;
  stop) cmd_stop ;;
  status) cmd_status ;;
  env) echo "export SLURM_CONF=$DIR/etc/slurm.conf" ;;
  *) usage ;;
esac
