#!/usr/bin/env bash
# A single-node Slurm cluster on this machine: munged for authentication, slurmctld and slurmd
# on localhost, one partition holding this machine's CPUs. For tools/slurm-test.sh (run by
# .ci/run) and for trying the README's array job by hand. Needs root and Debian's slurm-wlm
# and munge (tools/install-deps.sh --slurm). The configuration, state and logs live in DIR
# (default /tmp/trajsim-slurm), never in /etc/slurm: point Slurm's commands at it with
# SLURM_CONF=DIR/slurm.conf.
#   tools/slurm-local.sh start [DIR]   configure and start; returns when the node is idle
#   tools/slurm-local.sh stop [DIR]    stop slurmd and slurmctld (munged keeps running)
set -euo pipefail
cmd=${1:-}
dir=${2:-/tmp/trajsim-slurm}
conf=$dir/slurm.conf
export SLURM_CONF=$conf

die() {
  echo "slurm-local: $*" >&2
  exit 2
}

# whether process $1 is gone (or a zombie: exited, not yet reaped by whoever started us)
gone() { ! kill -0 "$1" 2>/dev/null || [ "$(awk '{print $3}' "/proc/$1/stat" 2>/dev/null)" = Z ]; }

stop() {
  for pidfile in "$dir/slurmd.pid" "$dir/slurmctld.pid"; do
    if [ -f "$pidfile" ]; then
      pid=$(cat "$pidfile")
      kill "$pid" 2>/dev/null || true
      # slurmctld saves its state as it exits: wait for it (at most 10 s)
      for _ in $(seq 100); do
        gone "$pid" && break
        sleep 0.1
      done
      rm -f "$pidfile"
    fi
  done
}

case $cmd in
  start) ;;
  stop)
    stop
    exit 0
    ;;
  *) die "usage: tools/slurm-local.sh start|stop [DIR]" ;;
esac

[ "$(id -u)" -eq 0 ] || die "needs root (slurmd starts the jobs as their user)"
for exe in munged slurmctld slurmd sinfo; do
  command -v "$exe" >/dev/null || [ -x "/usr/sbin/$exe" ] ||
    die "$exe not found: install Debian's slurm-wlm and munge (tools/install-deps.sh --slurm)"
done

# munge: the package made /etc/munge/munge.key; the daemon runs as its own user
if ! pgrep -x munged >/dev/null; then
  install -d -o munge -g munge -m 0755 /run/munge
  runuser -u munge -- /usr/sbin/munged
fi
munge -n | unmunge >/dev/null || die "munge does not authenticate (see /var/log/munge/munged.log)"

stop
for daemon in slurmctld slurmd; do
  for pid in $(pgrep -x "$daemon" || true); do
    gone "$pid" || die "a $daemon is already running (pid $pid), not started from $dir: stop it first"
  done
done
mkdir -p "$dir/spool" "$dir/state"
host=$(hostname -s)
cpus=$(nproc)
# memory in MB as slurmd counts it, less a margin (a node with less than it claims is drained)
mem=$(awk '/MemTotal/ {print int($2 / 1024 * 0.9)}' /proc/meminfo)
cat >"$conf" <<EOF
# written by tools/slurm-local.sh: one node, this machine; no cgroups, no accounting
ClusterName=trajsim-local
SlurmctldHost=$host(127.0.0.1)
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
# (the main scheduler, which also starts jobs whose dependency is met, every second instead of
# every minute: a small sweep's merge then follows its shards at once)
SchedulerParameters=sched_interval=1,bf_interval=1
ReturnToService=2
MpiDefault=none
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmdSpoolDir=$dir/spool
StateSaveLocation=$dir/state
SlurmctldLogFile=$dir/slurmctld.log
SlurmdLogFile=$dir/slurmd.log
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$mem State=UNKNOWN
PartitionName=local Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF

/usr/sbin/slurmctld -c -f "$conf"
/usr/sbin/slurmd -f "$conf"

# the node registers within seconds; give it 60
for _ in $(seq 120); do
  state=$(sinfo -h -N -o '%T' 2>/dev/null | head -1 || true)
  if [ "$state" = idle ]; then
    echo "slurm-local: node $host idle ($cpus CPUs, $mem MB); export SLURM_CONF=$conf"
    exit 0
  fi
  sleep 0.5
done
echo "slurm-local: the node did not come up (state '${state:-none}'); the logs:" >&2
tail -20 "$dir/slurmctld.log" "$dir/slurmd.log" >&2 || true
stop
exit 1
