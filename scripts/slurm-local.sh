#!/usr/bin/env bash
# A one-node Slurm cluster on this machine, for trying `dammp slurm ...` and for its
# tests: munge, slurmctld and slurmd started by hand (no systemd needed), with their
# configuration, state and logs in a directory of their own.
#
#   scripts/slurm-local.sh start DIR [PORT]   start it (PORT: slurmctld's, slurmd takes
#                                             PORT+1; default 6817) and print the path of
#                                             its slurm.conf (point SLURM_CONF at it)
#   scripts/slurm-local.sh stop DIR           stop its daemons (and munged, if start
#                                             started it)
#
# Needs root and Debian's `slurm-wlm` and `munge` packages. The node's layout is what
# `slurmd -C` finds; the one partition is `debug`.
set -euo pipefail

usage() { echo "usage: $0 start DIR [PORT] | stop DIR" >&2; exit 2; }
[ $# -ge 2 ] || usage
cmd=$1
dir=$(realpath -m "$2")
port=${3:-6817}

for tool in slurmctld slurmd munged; do
  command -v "$tool" >/dev/null || [ -x "/usr/sbin/$tool" ] || {
    echo "no $tool here: install Debian's slurm-wlm and munge packages" >&2
    exit 1
  }
done
[ "$(id -u)" -eq 0 ] || { echo "$0 needs root (slurmd runs the tasks as their user)" >&2; exit 1; }

conf=$dir/slurm.conf

stop_pidfile() {
  local file=$1
  [ -f "$file" ] || return 0
  local pid
  pid=$(cat "$file")
  if kill -0 "$pid" 2>/dev/null; then
    kill -CONT "$pid" 2>/dev/null || true
    kill "$pid" 2>/dev/null || true
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$pid" 2>/dev/null || true
  fi
  rm -f "$file"
}

case "$cmd" in
  start)
    mkdir -p "$dir/state" "$dir/spool"
    host=$(hostname -s)
    # The node as slurmd sees it, without its memory (tasks ask for none).
    layout=$(slurmd -C | head -1 | sed -E 's/ RealMemory=[0-9]+//')
    cat >"$conf" <<EOF
ClusterName=dammp-local
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$port
SlurmdPort=$((port + 1))
SlurmUser=root
AuthType=auth/munge
AuthInfo=cred_expire=10
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerParameters=batch_sched_delay=0,bf_interval=1
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/slurmctld.log
SlurmdLogFile=$dir/slurmd.log
ReturnToService=2
SlurmdTimeout=10
MinJobAge=300
$layout NodeAddr=127.0.0.1 State=UNKNOWN
PartitionName=debug Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
    # munged, unless one answers already (a stopped one may linger as a zombie, so ask
    # it rather than the process list); --force takes over a stale socket.
    if ! { munge -n | unmunge; } >/dev/null 2>&1; then
      install -d -o munge -g munge /run/munge
      runuser -u munge -- /usr/sbin/munged --force
      touch "$dir/munged.ours"
    fi
    munge -n | unmunge >/dev/null || { echo "munge does not answer" >&2; exit 1; }
    if ! { [ -f "$dir/slurmctld.pid" ] && kill -0 "$(cat "$dir/slurmctld.pid")" 2>/dev/null; }; then
      slurmctld -f "$conf"
    fi
    if ! { [ -f "$dir/slurmd.pid" ] && kill -0 "$(cat "$dir/slurmd.pid")" 2>/dev/null; }; then
      slurmd -f "$conf"
    fi
    # Ready once the node is idle (or mixed/allocated by earlier work).
    for _ in $(seq 300); do
      state=$(SLURM_CONF=$conf sinfo -h -N -o '%T' 2>/dev/null | head -1 || true)
      case "$state" in idle*|mixed*|allocated*) echo "$conf"; exit 0 ;; esac
      sleep 0.2
    done
    echo "the node did not come up (state: ${state:-none}); see $dir/slurmctld.log and $dir/slurmd.log" >&2
    exit 1
    ;;
  stop)
    stop_pidfile "$dir/slurmd.pid"
    stop_pidfile "$dir/slurmctld.pid"
    # munged too, when this script started it.
    if [ -f "$dir/munged.ours" ]; then
      [ -f /run/munge/munged.pid ] && kill "$(cat /run/munge/munged.pid)" 2>/dev/null || true
      rm -f "$dir/munged.ours"
    fi
    ;;
  *) usage ;;
esac
