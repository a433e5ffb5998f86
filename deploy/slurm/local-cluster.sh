#!/usr/bin/env bash
# A one-node Slurm cluster on this machine, to try the job array without a real cluster:
#   sudo deploy/slurm/local-cluster.sh up       # installs Slurm and munge if missing, starts them
#   export SLURM_CONF=/tmp/nfnav-slurm/slurm.conf   # as `up` prints; then sbatch, squeue, sinfo
#   SHARDS=4 deploy/slurm/submit.sh worlds/suites/paper.ron
#   sudo deploy/slurm/local-cluster.sh down     # stops what `up` started
# `install` only installs the packages (Debian's slurmctld, slurmd, slurm-client, munge).
# Needs root (Slurm's node daemon runs jobs as their users) and Debian's packages; no systemd.
# Everything lives in NFNAV_SLURM_DIR (default /tmp/nfnav-slurm): the configuration, the
# daemons' state, logs and process ids. The daemons are stopped by the ids `up` recorded (and
# only while those processes are still the ones it started), never by name. The cluster takes
# Slurm's default ports (6817, 6818): another Slurm cluster on the machine must be stopped first.
set -euo pipefail
dir=${NFNAV_SLURM_DIR:-/tmp/nfnav-slurm}
conf=$dir/slurm.conf

die() { echo "local-cluster: $*" >&2; exit 1; }

install() {
  if command -v slurmctld >/dev/null && command -v slurmd >/dev/null && command -v sbatch >/dev/null &&
    command -v munged >/dev/null; then
    return
  fi
  [ "$(id -u)" = 0 ] || die "installing Slurm needs root (apt-get)"
  command -v apt-get >/dev/null || die "no apt-get: install slurmctld, slurmd, slurm-client and munge yourself"
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends \
    slurmctld slurmd slurm-client munge >/dev/null
}

# Whether the process of a pid file is alive and is the one started (its command line holds
# $2), so a pid reused by another process is never taken for it, nor signalled.
alive() {
  [ -f "$1" ] || return 1
  local pid
  pid=$(cat "$1")
  kill -0 "$pid" 2>/dev/null && tr '\0' ' ' <"/proc/$pid/cmdline" 2>/dev/null | grep -qF -- "$2"
}

# Starts a daemon in its own session (it outlives this script) and records its pid.
start() {
  local name=$1
  shift
  setsid "$@" >"$dir/$name.out" 2>&1 < /dev/null &
  echo $! >"$dir/$name.pid"
}

up() {
  install
  [ "$(id -u)" = 0 ] || die "the daemons need root"
  if alive "$dir/slurmctld.pid" "$conf" || alive "$dir/slurmd.pid" "$conf"; then
    die "a cluster of $dir is running already (down first)"
  fi
  mkdir -p "$dir/state" "$dir/spool"
  local host
  host=$(hostname -s)
  cat >"$conf" <<EOF
ClusterName=nfnav
SlurmctldHost=$host
SlurmUser=root
AuthType=auth/munge
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.own.pid
SlurmdPidFile=$dir/slurmd.own.pid
SlurmctldLogFile=$dir/slurmctld.log
SlurmdLogFile=$dir/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/backfill
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
MpiDefault=none
MailProg=/bin/true
ReturnToService=2
# A summary job waiting on a failed shard is cancelled instead of pending for ever.
DependencyParameters=kill_invalid_depend
# Finished jobs stay visible to scontrol for 10 minutes (there is no accounting database).
MinJobAge=600
NodeName=$host CPUs=$(nproc) State=UNKNOWN
PartitionName=debug Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF
  # munge authenticates the daemons to each other; the package made its key and user.
  if ! alive /run/munge/munged.pid munged; then
    mkdir -p /run/munge
    chown munge:munge /run/munge
    runuser -u munge -- /usr/sbin/munged
    touch "$dir/munged.ours"
  fi
  start slurmctld /usr/sbin/slurmctld -D -f "$conf"
  start slurmd /usr/sbin/slurmd -D -f "$conf"
  for _ in $(seq 1 60); do
    if [ "$(SLURM_CONF=$conf sinfo -h -o %T 2>/dev/null)" = idle ]; then
      echo "local-cluster: up, one node of $(nproc) CPUs; export SLURM_CONF=$conf"
      return
    fi
    alive "$dir/slurmctld.pid" "$conf" || die "slurmctld exited: $(tail -n 5 "$dir/slurmctld.out" "$dir/slurmctld.log" 2>/dev/null)"
    alive "$dir/slurmd.pid" "$conf" || die "slurmd exited: $(tail -n 5 "$dir/slurmd.out" "$dir/slurmd.log" 2>/dev/null)"
    sleep 0.5
  done
  die "the node did not become idle in 30 s (see $dir/*.log)"
}

stop() {
  local pidfile=$1 pid
  alive "$pidfile" "$2" || { rm -f "$pidfile"; return 0; }
  pid=$(cat "$pidfile")
  kill "$pid" 2>/dev/null || true
  for _ in $(seq 1 50); do
    kill -0 "$pid" 2>/dev/null || break
    sleep 0.2
  done
  if kill -0 "$pid" 2>/dev/null; then kill -9 "$pid" 2>/dev/null || true; fi
  rm -f "$pidfile"
}

down() {
  stop "$dir/slurmd.pid" "$conf"
  stop "$dir/slurmctld.pid" "$conf"
  if [ -f "$dir/munged.ours" ]; then
    stop /run/munge/munged.pid munged
    rm -f "$dir/munged.ours"
  fi
  echo "local-cluster: down"
}

case "${1:-}" in
  install) install ;;
  up) up ;;
  down) down ;;
  *) die "usage: $0 install|up|down" ;;
esac
