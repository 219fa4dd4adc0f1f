#!/usr/bin/env bash
# A real single-node Slurm cluster on localhost, for the tests of SCHEDULER=slurm pipelines:
#   slurm-local.sh start DIR   writes DIR/slurm.conf, starts munged, slurmctld and slurmd
#   slurm-local.sh stop DIR    stops them
# Needs the Debian packages slurm-wlm and munge, and root (slurmd runs jobs as their user).
# Use the cluster with SLURM_CONF=DIR/slurm.conf in the environment.
set -euo pipefail
cmd="${1:?usage: slurm-local.sh start|stop DIR}"
dir="$(mkdir -p "${2:?usage: slurm-local.sh start|stop DIR}" && cd "$2" && pwd)"
conf="$dir/slurm.conf"
host="$(hostname -s)"

stop() {
  for name in slurmd slurmctld; do
    [ -f "$dir/$name.pid" ] && kill "$(cat "$dir/$name.pid")" 2>/dev/null || true
  done
  [ -f "$dir/munged.pid" ] && kill "$(cat "$dir/munged.pid")" 2>/dev/null || true
  sleep 1
  rm -f "$dir"/*.pid
}

case "$cmd" in
start)
  stop
  mkdir -p "$dir/state" "$dir/spool" "$dir/munge" "$dir/log"
  chmod 700 "$dir/munge"
  [ -f "$dir/munge/munge.key" ] || { dd if=/dev/urandom of="$dir/munge/munge.key" bs=1024 count=1 2>/dev/null; chmod 400 "$dir/munge/munge.key"; }
  munged --force --key-file="$dir/munge/munge.key" --socket="$dir/munge/socket" \
    --pid-file="$dir/munged.pid" --log-file="$dir/log/munged.log" --seed-file="$dir/munge/seed"
  cpus="$(nproc)"
  mem="$(awk '/MemTotal/ {print int($2 / 1024 * 0.9)}' /proc/meminfo)"
  cat > "$conf" <<CONF
ClusterName=pdcgm-local
SlurmctldHost=$host
SlurmUser=root
AuthType=auth/munge
AuthInfo=socket=$dir/munge/socket
CredType=cred/munge
MpiDefault=none
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
ReturnToService=2
# sbatch --wait polls a job every 2 s, then 8, then 32 while MinJobAge (default 300 s) allows:
# a 9 s sweep returned after 42 s. At 4 s it keeps polling every 2 s; a finished job's record
# still lives ≥ 4 s (slurmctld purges once a minute), longer than a dependant waits for it.
MinJobAge=4
# A job whose dependency or array slot frees starts 1 s later, not 3 (the default delay).
SchedulerParameters=batch_sched_delay=0
SchedulerType=sched/backfill
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
SlurmctldPort=6817
SlurmdPort=6818
NodeName=$host CPUs=$cpus RealMemory=$mem State=UNKNOWN
PartitionName=local Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
  SLURM_CONF="$conf" slurmctld -f "$conf"
  SLURM_CONF="$conf" slurmd -f "$conf"
  for _ in $(seq 1 30); do
    if SLURM_CONF="$conf" sinfo -h -o %t 2>/dev/null | grep -qE '^(idle|mix|alloc)'; then
      echo "slurm-local: up ($host, $cpus CPUs), SLURM_CONF=$conf"
      exit 0
    fi
    sleep 1
  done
  echo "slurm-local: the node did not come up; see $dir/log" >&2
  exit 1
  ;;
stop)
  stop
  echo "slurm-local: stopped"
  ;;
*)
  echo "usage: slurm-local.sh start|stop DIR" >&2
  exit 2
  ;;
esac
