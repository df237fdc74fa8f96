#!/usr/bin/env bash
# A real one-node SLURM on this machine, to run the pipeline through Snakemake's SLURM executor
# (profiles/slurm/) and test it (tests/workflow/test_slurm.py). As root on Debian, no systemd:
#
#   scripts/slurm_one_node.sh install   # apt: Debian's slurm-wlm and munge (bounded, see below)
#   scripts/slurm_one_node.sh start     # a munge key, slurm.conf for this node, the daemons
#   scripts/slurm_one_node.sh status    # sinfo
#   scripts/slurm_one_node.sh stop      # scontrol shutdown, munged stopped
#
# `stop` ends only the daemons this script started, by the pid files it keeps in its state
# folder (slurmctld's and slurmd's, as slurm.conf names them, and munged's where `start` started
# it), each only while that pid is still a process of that name: never a daemon by name.
#
# No accounting (no slurmdbd): the profile asks the executor for `squeue` status checks, and
# MinJobAge keeps finished jobs visible to squeue long enough for Snakemake to see them end.
# The node offers the CPUs and memory that `slurmd -C` finds (RealMemory above that would
# drain the node). Exit status 0 on success; `install` and `start` exit 1 with the reason
# otherwise (the test skips with it). SLURM_ONE_NODE_TIMEOUT bounds apt and start-up (s).
set -u
limit="${SLURM_ONE_NODE_TIMEOUT:-600}"
conf_dir="${SLURM_ONE_NODE_CONF_DIR:-/etc/slurm}"
state_dir="${SLURM_ONE_NODE_STATE_DIR:-/var/lib/slurm-one-node}"
log_dir="${SLURM_ONE_NODE_LOG_DIR:-/var/log/slurm-one-node}"
marker="Written by scripts/slurm_one_node.sh"

fail() {
  echo "slurm_one_node: $*" >&2
  exit 1
}

require_root() {
  [ "$(id -u)" -eq 0 ] || fail "needs root (it installs packages and starts daemons)"
}

install() {
  require_root
  if command -v slurmctld >/dev/null 2>&1 && command -v munged >/dev/null 2>&1; then
    echo "slurm_one_node: slurm-wlm and munge already installed"
    return 0
  fi
  command -v apt-get >/dev/null 2>&1 || fail "no apt-get: install slurm-wlm and munge by hand"
  local start
  start=$(date +%s)
  export DEBIAN_FRONTEND=noninteractive
  timeout "$limit" apt-get update -qq >/dev/null 2>&1 || fail "apt-get update failed"
  timeout "$limit" apt-get install -y -qq --no-install-recommends slurm-wlm munge \
    >/dev/null 2>&1 || fail "apt-get install slurm-wlm munge failed"
  echo "slurm_one_node: slurm-wlm and munge installed in $(($(date +%s) - start)) s"
}

start_munge() {
  if [ ! -s /etc/munge/munge.key ]; then
    mungekey --create --keyfile=/etc/munge/munge.key >/dev/null 2>&1 ||
      dd if=/dev/urandom of=/etc/munge/munge.key bs=1024 count=1 2>/dev/null
  fi
  chown munge:munge /etc/munge/munge.key && chmod 0400 /etc/munge/munge.key
  # without systemd nobody makes munged's socket directory
  mkdir -p /run/munge /var/log/munge /var/lib/munge
  chown munge:munge /run/munge /var/log/munge /var/lib/munge
  chmod 0755 /run/munge
  if ! munge -n 2>/dev/null | unmunge >/dev/null 2>&1; then
    runuser -u munge -- /usr/sbin/munged || fail "munged did not start"
    # ours to stop: munged's own pid file, copied where `stop` looks (munged cannot write there)
    mkdir -p "$state_dir"
    cp /run/munge/munged.pid "$state_dir/munged.pid" 2>/dev/null
  fi
  munge -n | unmunge >/dev/null 2>&1 || fail "munge does not answer"
}

write_config() {
  local node cpus memory
  node=$(hostname -s)
  # the node as slurmd sees it: CPUs, Boards, Sockets, Cores, Threads, RealMemory
  read -r cpus memory < <(slurmd -C | awk '
    /^NodeName/ { for (i = 1; i <= NF; i++) { split($i, kv, "=");
      if (kv[1] == "CPUs") c = kv[2]; if (kv[1] == "RealMemory") m = kv[2] } }
    END { print c, m }')
  [ -n "$cpus" ] && [ -n "$memory" ] || fail "slurmd -C did not report CPUs and RealMemory"
  mkdir -p "$conf_dir" "$state_dir/ctld" "$state_dir/d" "$log_dir"
  cat >"$conf_dir/slurm.conf" <<EOF
# $marker: one node, no accounting, no cgroups, no systemd.
ClusterName=attrition
SlurmctldHost=$node(127.0.0.1)
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
StateSaveLocation=$state_dir/ctld
SlurmdSpoolDir=$state_dir/d
SlurmctldPidFile=$state_dir/slurmctld.pid
SlurmdPidFile=$state_dir/slurmd.pid
SlurmctldLogFile=$log_dir/slurmctld.log
SlurmdLogFile=$log_dir/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
ReturnToService=2
# finished jobs stay in squeue's view for 10 min: the executor's status checks see them end
MinJobAge=600
SlurmctldTimeout=60
SlurmdTimeout=60
NodeName=$node NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$memory State=UNKNOWN
PartitionName=main Nodes=$node Default=YES MaxTime=INFINITE State=UP
EOF
  echo "slurm_one_node: node $node, $cpus CPUs, $memory MB"
}

start() {
  require_root
  command -v slurmctld >/dev/null 2>&1 || fail "slurm-wlm not installed (run: $0 install)"
  # never take over a SLURM this script did not configure
  if [ -e "$conf_dir/slurm.conf" ] && ! head -1 "$conf_dir/slurm.conf" | grep -q "$marker"; then
    fail "$conf_dir/slurm.conf was not written by this script: leaving that SLURM alone"
  fi
  stop >/dev/null 2>&1
  start_munge
  write_config
  slurmctld || fail "slurmctld did not start (see $log_dir/slurmctld.log)"
  slurmd || fail "slurmd did not start (see $log_dir/slurmd.log)"
  local waited=0
  until [ "$(sinfo -h -o %T 2>/dev/null | head -1)" = "idle" ]; do
    sleep 1
    waited=$((waited + 1))
    if [ "$waited" -ge 60 ] || [ "$waited" -ge "$limit" ]; then
      sinfo -N -l >&2 2>/dev/null
      fail "the node is not idle after ${waited} s (see $log_dir/)"
    fi
  done
  echo "slurm_one_node: up in about ${waited} s"
  sinfo
}

stop() {
  if [ -e "$conf_dir/slurm.conf" ] && ! head -1 "$conf_dir/slurm.conf" | grep -q "$marker"; then
    fail "$conf_dir/slurm.conf was not written by this script: leaving that SLURM alone"
  fi
  scontrol shutdown >/dev/null 2>&1
  local name
  for name in slurmctld slurmd munged; do
    stop_own "$name" "$state_dir/$name.pid"
  done
  echo "slurm_one_node: stopped"
}

# Whether process `pid` is running (not a zombie) as `name`.
running_as() {
  local state
  state=$(ps -o stat=,comm= -p "$1" 2>/dev/null) || return 1
  case "$state" in Z*) return 1 ;; esac
  [ "${state##* }" = "$2" ]
}

# End the daemon `name` whose pid `pidfile` holds, if that pid is still a process of that name
# (a pid file outlives its process, and pids are reused): TERM, then KILL after 10 s.
stop_own() {
  local name="$1" pidfile="$2" pid waited=0
  pid=$(cat "$pidfile" 2>/dev/null) || return 0
  if running_as "$pid" "$name"; then
    kill "$pid" 2>/dev/null
    while running_as "$pid" "$name" && [ "$waited" -lt 10 ]; do
      sleep 1
      waited=$((waited + 1))
    done
    running_as "$pid" "$name" && kill -9 "$pid" 2>/dev/null
  fi
  rm -f "$pidfile"
}

case "${1:-}" in
  install) install ;;
  start) start ;;
  stop) stop ;;
  status) sinfo ;;
  *)
    echo "usage: $0 install|start|status|stop" >&2
    exit 2
    ;;
esac
