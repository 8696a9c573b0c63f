#!/usr/bin/env bash
# A one-node Slurm cluster on this machine, for tests and trying the batch scripts:
# munged (as the munge user), slurmctld and slurmd (as root), started directly (no
# systemd, no cgroup plugins), with the configuration, state, logs and munge socket in
# one folder.
#
#   local-cluster.sh start [DIR]   start the daemons; prints `export ...` lines for the
#                                  clients (eval "$(local-cluster.sh start)")
#   local-cluster.sh status [DIR]  the daemons' state and sinfo
#   local-cluster.sh stop [DIR]    stop exactly the daemons this folder's start began
#
# DIR defaults to $BINPICK_SLURM_DIR; `start` without either makes a temporary folder.
# Ports: $BINPICK_SLURM_PORT (slurmctld) and the next one (slurmd); by default two free
# ports, so the cluster never meets a real one on this machine. Exit status: 0 when the
# cluster is up; 3 when a daemon cannot start (the reason on stderr, the logs in DIR).
set -euo pipefail

usage() { echo "usage: local-cluster.sh start|stop|status [DIR]" >&2; exit 2; }
die() { echo "local-cluster: $*" >&2; exit 3; }

[ $# -ge 1 ] || usage
command="$1"
dir="${2:-${BINPICK_SLURM_DIR:-}}"

# Two consecutive free TCP ports on localhost.
free_ports() {
  /usr/bin/python3 - <<'PY'
import socket
for base in range(20000, 60000, 2):
    try:
        socks = []
        for p in (base, base + 1):
            s = socket.socket(); s.bind(("127.0.0.1", p)); socks.append(s)
        print(base); break
    except OSError:
        for s in socks: s.close()
PY
}

# slurm.conf for this node: the node line as slurmd -C reports it.
write_conf() {
  local port="$1" host node_line
  host="$(hostname -s)"
  node_line="$(slurmd -C | head -n 1)"
  cat >"$dir/slurm.conf" <<CONF
# Written by scripts/slurm/local-cluster.sh: a one-node test cluster.
ClusterName=binpick-local
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$port
SlurmdPort=$((port + 1))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$dir/munge/munge.socket
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
ProctrackType=proctrack/pgid
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/backfill
MpiDefault=none
MailProg=/bin/true
ReturnToService=2
SlurmctldTimeout=30
SlurmdTimeout=30
KillWait=10
MinJobAge=3600
$node_line NodeAddr=127.0.0.1 State=UNKNOWN
PartitionName=local Nodes=ALL Default=YES MaxTime=INFINITE State=UP
CONF
}

# Starts "$@" in the background, its output in log/NAME.out, its pid in NAME.started.
launch() {
  local name="$1"
  shift
  "$@" >"$dir/log/$name.out" 2>&1 &
  echo $! >"$dir/$name.started"
}

# Waits (up to 30 s) until "$@" succeeds.
wait_for() {
  local what="$1"
  shift
  for _ in $(seq 1 60); do
    "$@" >/dev/null 2>&1 && return 0
    sleep 0.5
  done
  die "$what did not come up within 30 s (logs in $dir/log)"
}

alive() { [ -f "$dir/$1.started" ] && kill -0 "$(cat "$dir/$1.started")" 2>/dev/null; }

start() {
  for tool in munged slurmctld slurmd sinfo; do
    command -v "$tool" >/dev/null || die "$tool not found (apt-get install slurm-wlm munge)"
  done
  [ "$(id -u)" -eq 0 ] || die "needs root (slurmd runs jobs as their users)"
  id munge >/dev/null 2>&1 || die "no munge user (apt-get install munge)"
  [ -r /etc/munge/munge.key ] || die "no /etc/munge/munge.key"
  if [ -z "$dir" ]; then dir="$(mktemp -d /tmp/binpick-slurm.XXXXXX)"; fi
  mkdir -p "$dir"
  dir="$(cd "$dir" && pwd)"
  ! alive slurmctld || die "a cluster of $dir is already running"
  chmod 755 "$dir"
  mkdir -p "$dir/state" "$dir/spool" "$dir/log" "$dir/munge"
  chown munge:munge "$dir/munge"
  chmod 700 "$dir/munge"
  write_conf "${BINPICK_SLURM_PORT:-$(free_ports)}"
  export SLURM_CONF="$dir/slurm.conf"

  # munged: its own socket in DIR, so it never meets the machine's munged.
  launch munged setpriv --reuid=munge --regid=munge --init-groups munged --foreground --force \
    --socket="$dir/munge/munge.socket" --pid-file="$dir/munge/munged.pid" \
    --log-file="$dir/munge/munged.log" --seed-file="$dir/munge/munged.seed"
  wait_for munged test -S "$dir/munge/munge.socket"
  launch slurmctld slurmctld -D -i -f "$SLURM_CONF"
  wait_for slurmctld scontrol ping
  launch slurmd slurmd -D -f "$SLURM_CONF"
  wait_for "slurmd (node idle)" node_idle
  echo "export BINPICK_SLURM_DIR=$dir"
  echo "export SLURM_CONF=$dir/slurm.conf"
}

node_idle() { sinfo -h -o %t | grep -qx 'idle'; }

# Stops the daemons in reverse order: TERM, then KILL after 10 s.
stop() {
  [ -n "$dir" ] && [ -d "$dir" ] || die "stop: name the cluster's folder (or set BINPICK_SLURM_DIR)"
  local name pid
  # This cluster's jobs first, so that no job step outlives its slurmd.
  if alive slurmctld; then
    SLURM_CONF="$dir/slurm.conf" scancel --user="$(id -un)" >/dev/null 2>&1 || true
    for _ in $(seq 1 20); do
      [ -z "$(SLURM_CONF="$dir/slurm.conf" squeue -h -o %i 2>/dev/null)" ] && break
      sleep 0.5
    done
  fi
  for name in slurmd slurmctld munged; do
    [ -f "$dir/$name.started" ] || continue
    pid="$(cat "$dir/$name.started")"
    if kill -0 "$pid" 2>/dev/null; then
      kill -TERM "$pid" 2>/dev/null || true
      for _ in $(seq 1 20); do kill -0 "$pid" 2>/dev/null || break; sleep 0.5; done
      kill -0 "$pid" 2>/dev/null && kill -KILL "$pid" 2>/dev/null || true
    fi
    rm -f "$dir/$name.started"
  done
  echo "local-cluster: stopped the daemons of $dir"
}

status() {
  [ -n "$dir" ] && [ -d "$dir" ] || die "status: name the cluster's folder (or set BINPICK_SLURM_DIR)"
  local name
  for name in munged slurmctld slurmd; do
    if alive "$name"; then echo "$name: running (pid $(cat "$dir/$name.started"))"
    else echo "$name: not running"; fi
  done
  SLURM_CONF="$dir/slurm.conf" sinfo 2>&1 || true
}

case "$command" in
  start) start ;;
  stop) stop ;;
  status) status ;;
  *) usage ;;
esac
