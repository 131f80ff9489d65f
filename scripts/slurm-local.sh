#!/usr/bin/env bash
# A private one-node Slurm cluster for tests, entirely under DIR: its own slurm.conf (every
# client and daemon reads the file SLURM_CONF names), munge key and socket, spool folders,
# logs and PID files, on ports of its own on this host. Nothing in /etc, no systemd, no
# service scripts (Debian's policy-rc.d would block them). Needs root (slurmd starts jobs as
# their user) and Debian's slurm-wlm and munge (scripts/install-deps.sh installs them).
#
#   scripts/slurm-local.sh start DIR   # about 2 s to an idle node; prints the SLURM_CONF line
#   scripts/slurm-local.sh stop DIR    # stops the daemons by their PID files
#
# Measured facts behind it: ../shared/notes/slurm-local.md.
set -euo pipefail

usage() { echo "usage: $0 start|stop DIR" >&2; exit 2; }
[ $# -eq 2 ] || usage
action=$1
mkdir -p "$2"
dir=$(cd "$2" && pwd)
conf=$dir/slurm.conf

# Stops the process of a PID file: TERM, then KILL after 10 s.
stop_pid() {
  [ -f "$1" ] || return 0
  local pid
  pid=$(cat "$1")
  kill "$pid" 2>/dev/null || true
  for _ in $(seq 100); do kill -0 "$pid" 2>/dev/null || { rm -f "$1"; return 0; }; sleep 0.1; done
  kill -9 "$pid" 2>/dev/null || true
  rm -f "$1"
}

start() {
  [ "$(id -u)" -eq 0 ] || { echo "$0: a private Slurm needs root (slurmd runs jobs as their user)" >&2; exit 1; }
  for b in munged slurmctld slurmd sinfo; do
    command -v "$b" >/dev/null || { echo "$0: $b is missing: run scripts/install-deps.sh" >&2; exit 1; }
  done
  chmod 755 "$dir"  # munged runs as munge and must reach its folder
  runuser -u munge -- test -x "$dir" ||
    { echo "$0: the munge user cannot reach $dir: every folder above it must be world-executable" >&2; exit 1; }
  # The key stays private to munge; its socket's folder must be open to every client.
  mkdir -p "$dir/munge" "$dir/munge-socket" "$dir/spool/ctld" "$dir/spool/d" "$dir/log"
  chown munge: "$dir/munge" "$dir/munge-socket"
  chmod 700 "$dir/munge"
  chmod 755 "$dir/munge-socket"
  if [ ! -f "$dir/munge/munge.key" ]; then
    dd if=/dev/urandom of="$dir/munge/munge.key" bs=1024 count=1 status=none
    chown munge: "$dir/munge/munge.key"
    chmod 400 "$dir/munge/munge.key"
  fi
  runuser -u munge -- munged --key-file="$dir/munge/munge.key" --socket="$dir/munge-socket/munge.socket" \
    --pid-file="$dir/munge/munged.pid" --log-file="$dir/munge/munged.log" --seed-file="$dir/munge/munged.seed"

  local host cpus mem
  host=$(hostname -s)
  cpus=$(nproc)
  mem=$(awk '/MemTotal/ {print int($2 / 1024)}' /proc/meminfo)
  cat > "$conf" <<EOF
# A private test cluster written by scripts/slurm-local.sh; removed with its folder.
ClusterName=spa-local
SlurmctldHost=$host
SlurmctldPort=16817
SlurmdPort=16818
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$dir/munge-socket/munge.socket
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$dir/spool/ctld
SlurmdSpoolDir=$dir/spool/d
SlurmctldPidFile=$dir/ctld.pid
SlurmdPidFile=$dir/d.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
MpiDefault=none
ReturnToService=2
KillWait=60
MailProg=/bin/true
JobCompType=jobcomp/none
AccountingStorageType=accounting_storage/none
SchedulerParameters=sched_interval=2
NodeName=$host CPUs=$cpus CoresPerSocket=$cpus ThreadsPerCore=1 RealMemory=$mem State=UNKNOWN
PartitionName=debug Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
  export SLURM_CONF=$conf
  slurmctld -f "$conf"
  slurmd -f "$conf"
  for _ in $(seq 150); do
    [ "$(sinfo -h -o %t 2>/dev/null)" = "idle" ] && { echo "export SLURM_CONF=$conf"; return 0; }
    sleep 0.2
  done
  echo "$0: the node did not come up within 30 s; logs in $dir/log" >&2
  stop
  exit 1
}

stop() {
  stop_pid "$dir/d.pid"
  stop_pid "$dir/ctld.pid"
  stop_pid "$dir/munge/munged.pid"
}

case $action in
  start) start ;;
  stop) stop ;;
  *) usage ;;
esac
