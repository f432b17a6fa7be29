#!/usr/bin/env bash
# Starts (or checks) a single-node Slurm cluster on this machine from the Debian 12 packages
# slurm-wlm and munge, for `preylab simulate|calibrate --executor slurm` and its integration
# test. Needs root. Idempotent: a cluster that already answers `sinfo` is left alone.
#
#   scripts/local-slurm.sh          start munged, slurmctld and slurmd; wait for the node
#   scripts/local-slurm.sh --stop   stop the three daemons this script started
#
# One node named after `hostname -s` with CPUs = `nproc`, select/cons_tres (CPUs are
# consumable, so an array runs `nproc` one-CPU tasks at a time), proctrack/linuxproc and
# task/none (no cgroups: works in containers), no accounting. State lives in /var/lib/preylab-slurm.
# Exit: 0 the cluster answers, 1 not root or packages missing, 2 a daemon did not start.
set -euo pipefail

state=/var/lib/preylab-slurm
conf_dir=/etc/slurm
conf=$conf_dir/slurm.conf

if [[ "${1:-}" == "--stop" ]]; then
  for daemon in slurmd slurmctld munged; do
    if [[ -f $state/$daemon.pid ]]; then
      kill "$(cat "$state/$daemon.pid")" 2>/dev/null || true
      rm -f "$state/$daemon.pid"
    fi
  done
  echo "local-slurm: stopped"
  exit 0
fi

if [[ $(id -u) -ne 0 ]]; then
  echo "local-slurm: must run as root (munge key, /etc/slurm, daemons)" >&2
  exit 1
fi
for tool in munged slurmctld slurmd sinfo sbatch; do
  if ! command -v "$tool" >/dev/null; then
    echo "local-slurm: $tool not found; install slurm-wlm and munge (scripts/install-deps.sh)" >&2
    exit 1
  fi
done

if timeout 10 sinfo -h -o '%T' 2>/dev/null | grep -Eq 'idle|mix|alloc'; then
  echo "local-slurm: cluster already up ($(sinfo -h -o '%N %c CPUs %T' | head -1))"
  exit 0
fi

node=$(hostname -s)
cpus=$(nproc)
mkdir -p "$state"/{ctld,d} "$conf_dir" /etc/munge /var/log/munge /run/munge /var/lib/munge

# munge: a shared key (random, 1024 bytes) owned by the munge user if it exists.
munge_user=root
if id munge >/dev/null 2>&1; then munge_user=munge; fi
if [[ ! -s /etc/munge/munge.key ]]; then
  dd if=/dev/urandom of=/etc/munge/munge.key bs=1024 count=1 status=none
fi
chown "$munge_user" /etc/munge/munge.key /etc/munge /var/log/munge /run/munge /var/lib/munge
chmod 0400 /etc/munge/munge.key
chmod 0700 /etc/munge /var/log/munge /var/lib/munge
chmod 0755 /run/munge
if ! munge -n 2>/dev/null | unmunge >/dev/null 2>&1; then
  if [[ $munge_user == root ]]; then
    munged --force
  else
    runuser -u munge -- munged --force
  fi
  pgrep -u "$munge_user" -n munged >"$state/munged.pid" || true
  for _ in $(seq 1 20); do
    munge -n 2>/dev/null | unmunge >/dev/null 2>&1 && break
    sleep 0.25
  done
fi
if ! munge -n | unmunge >/dev/null; then
  echo "local-slurm: munged did not start" >&2
  exit 2
fi

# Real memory in MB for the node line (slurmd refuses to register a node with less than configured).
memory_mb=$(awk '/MemTotal/ {print int($2 / 1024 * 0.9)}' /proc/meminfo)
cat >"$conf" <<EOF
# Written by preylab scripts/local-slurm.sh: a single-node test cluster.
ClusterName=preylab-local
SlurmctldHost=$node
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
StateSaveLocation=$state/ctld
SlurmdSpoolDir=$state/d
SlurmctldPidFile=$state/slurmctld.pid
SlurmdPidFile=$state/slurmd.pid
SlurmctldLogFile=$state/slurmctld.log
SlurmdLogFile=$state/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
MpiDefault=none
ReturnToService=2
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
MaxArraySize=100001
MinJobAge=300
SlurmctldTimeout=30
SlurmdTimeout=30
InactiveLimit=0
KillWait=5
NodeName=$node CPUs=$cpus RealMemory=$memory_mb State=UNKNOWN
PartitionName=debug Nodes=$node Default=YES MaxTime=INFINITE State=UP
EOF

if ! pgrep -x slurmctld >/dev/null; then
  slurmctld -c  # -c: start with a clean state (no jobs of an earlier cluster)
fi
if ! pgrep -x slurmd >/dev/null; then
  slurmd
fi
for _ in $(seq 1 60); do
  if timeout 5 sinfo -h -o '%T' 2>/dev/null | grep -Eq 'idle|mix|alloc'; then
    echo "local-slurm: up ($(sinfo -h -o '%N %c CPUs %T' | head -1))"
    exit 0
  fi
  scontrol update nodename="$node" state=resume >/dev/null 2>&1 || true
  sleep 1
done
echo "local-slurm: the node did not become idle; logs: $state/slurmctld.log $state/slurmd.log" >&2
sinfo >&2 || true
exit 2
