#!/usr/bin/env bash
# A real one-node SLURM cluster on localhost, for the slurm test tier.
#
#   scripts/slurm-test-cluster.sh start DIR   install what is missing, write DIR/slurm.conf,
#                                             start slurmctld and slurmd, wait for the node
#   scripts/slurm-test-cluster.sh stop DIR    stop exactly the daemons `start` recorded
#
# Why this way: the daemons run in the foreground mode (-D) under setsid, as
# root, without systemd, with their state, spool, logs and PIDs under DIR, so
# nothing outside DIR is touched and `stop` can kill exactly the recorded PIDs
# (never by name: another cluster may run on the same machine). Authentication
# is auth/none with cred/none (accepted by slurm 22.05), so no munged is
# needed. The ports are picked free at start, so two clusters do not collide.
# Clients find the cluster through SLURM_CONF=DIR/slurm.conf.
#
# `start` always exits 0 when it could not bring the cluster up for a reason
# of the machine (not root, no apt, the node never became idle): it writes
# the reason to DIR/skip-reason, and the tests skip with it. On success it
# writes DIR/ready.
set -uo pipefail

usage() {
  echo "usage: $0 start|stop DIR" >&2
  exit 2
}
[[ $# -eq 2 ]] || usage
action=$1
dir=$2

skip() {
  echo "$*" >"$dir/skip-reason"
  echo "slurm-test-cluster: not started: $*" >&2
  exit 0
}

stop_cluster() {
  for name in slurmd slurmctld; do
    local pidfile="$dir/$name.pid"
    [[ -f $pidfile ]] || continue
    local pid
    pid=$(cat "$pidfile")
    if [[ $pid =~ ^[0-9]+$ ]] && kill -0 "$pid" 2>/dev/null; then
      kill -TERM "$pid" 2>/dev/null
      for _ in $(seq 50); do
        kill -0 "$pid" 2>/dev/null || break
        sleep 0.1
      done
      kill -0 "$pid" 2>/dev/null && kill -KILL "$pid" 2>/dev/null
    fi
    rm -f "$pidfile"
  done
  rm -f "$dir/ready"
}

port_is_free() {
  ! ss -ltnH "sport = :$1" 2>/dev/null | grep -q .
}

free_port_pair() {
  local base
  for _ in $(seq 50); do
    base=$((20000 + RANDOM % 20000))
    if port_is_free "$base" && port_is_free $((base + 1)); then
      echo "$base"
      return 0
    fi
  done
  return 1
}

start_cluster() {
  mkdir -p "$dir"
  dir=$(cd "$dir" && pwd)
  stop_cluster  # a cluster left by an earlier start in this DIR
  rm -f "$dir/skip-reason"

  [[ $(id -u) -eq 0 ]] || skip "the SLURM daemons need root (running as uid $(id -u))"
  local packages=()
  command -v slurmctld >/dev/null || packages+=(slurmctld)
  command -v slurmd >/dev/null || packages+=(slurmd)
  command -v sbatch >/dev/null || packages+=(slurm-client)
  command -v munge >/dev/null || packages+=(munge)
  if [[ ${#packages[@]} -gt 0 ]]; then
    command -v apt-get >/dev/null || skip "apt-get is not available to install ${packages[*]}"
    echo "slurm-test-cluster: installing ${packages[*]}" >&2
    if ! DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
      "${packages[@]}" >"$dir/apt.log" 2>&1; then
      apt-get update >>"$dir/apt.log" 2>&1
      DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
        "${packages[@]}" >>"$dir/apt.log" 2>&1 ||
        skip "apt-get install ${packages[*]} failed: $(tail -n 3 "$dir/apt.log" | tr '\n' ' ')"
    fi
  fi
  for tool in slurmctld slurmd sbatch squeue sinfo scontrol scancel ss; do
    command -v "$tool" >/dev/null || skip "$tool is not installed"
  done

  local host ports node
  host=$(hostname -s)
  ports=$(free_port_pair) || skip "no free port pair for slurmctld and slurmd"
  # "NodeName=vm CPUs=2 Boards=1 ... RealMemory=7963": what slurmd sees here.
  node=$(slurmd -C 2>/dev/null | grep '^NodeName=' | head -n 1)
  [[ -n $node ]] || skip "slurmd -C printed no node line"
  node=$(sed -E "s/^NodeName=[^ ]+/NodeName=$host NodeAddr=127.0.0.1/" <<<"$node")

  mkdir -p "$dir/state" "$dir/spool"
  cat >"$dir/slurm.conf" <<EOF
# Written by scripts/slurm-test-cluster.sh: a one-node test cluster.
ClusterName=granudrag-test
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ports
SlurmdPort=$((ports + 1))
SlurmUser=root
SlurmdUser=root
AuthType=auth/none
CredType=cred/none
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/filetxt
JobCompLoc=$dir/jobcomp.txt
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.daemon.pid
SlurmdPidFile=$dir/slurmd.daemon.pid
SlurmctldLogFile=$dir/slurmctld.log
SlurmdLogFile=$dir/slurmd.log
SchedulerParameters=batch_sched_delay=0,sched_min_interval=0
ReturnToService=2
MinJobAge=300
MpiDefault=none
$node State=UNKNOWN
PartitionName=debug Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF

  export SLURM_CONF="$dir/slurm.conf"
  setsid slurmctld -D -i -f "$SLURM_CONF" </dev/null >"$dir/slurmctld.out" 2>&1 &
  echo $! >"$dir/slurmctld.pid"
  setsid slurmd -D -N "$host" -f "$SLURM_CONF" </dev/null >"$dir/slurmd.out" 2>&1 &
  echo $! >"$dir/slurmd.pid"

  local state=""
  for _ in $(seq 150); do
    state=$(sinfo -h -n "$host" -o '%T' 2>/dev/null | head -n 1)
    [[ $state == idle ]] && break
    sleep 0.2
  done
  if [[ $state != idle ]]; then
    local why
    why=$(tail -n 3 "$dir/slurmctld.log" "$dir/slurmd.log" 2>/dev/null | tr '\n' ' ')
    stop_cluster
    skip "the node did not become idle in 30 s (state '${state:-none}'): $why"
  fi
  touch "$dir/ready"
  echo "slurm-test-cluster: node $host idle; SLURM_CONF=$SLURM_CONF" >&2
}

case $action in
  start) start_cluster ;;
  stop)
    [[ -d $dir ]] || exit 0
    stop_cluster
    ;;
  *) usage ;;
esac
