#!/usr/bin/env bash
# A single-node Slurm on this machine, from Debian's slurm-wlm and munge packages
# (scripts/install-test-deps.sh installs them), to run docs/farm.md's job array for real:
#   scripts/slurm-local.sh start     munged, slurmctld and slurmd; waits (30 s at most) until
#                                    the node is idle, then prints the line to use on stdout:
#                                    eval "$(scripts/slurm-local.sh start)"
#   scripts/slurm-local.sh status    which of them run, sinfo and squeue
#   scripts/slurm-local.sh stop      cancels the jobs left, stops exactly the daemons start
#                                    started (their pid files) and waits until they are gone
# Everything lives in one run directory, /tmp/keybake-slurm or $KEYBAKE_SLURM_DIR: the munge
# key and socket, slurm.conf, state, spool, logs and pid files; nothing under /etc or /var is
# read or written, and a system Slurm or munged keeps running untouched (own ports, own
# socket; slurmctld and slurmd on the first two free ports from 16817, or $KEYBAKE_SLURM_PORT
# and the one after it). One node, "localhost", with this machine's CPUs (nproc) and memory;
# one partition, "local".
# No cgroup plugins (proctrack/linuxproc, task/none), so it runs in a container too.
# Each start is a fresh cluster: job state and logs of an earlier one are removed.
# Exit status: 0 done; 77 the daemons cannot start here (not root, a binary missing, the node
# never came up: the last line says why, after the tail of the daemon logs); 3 status: not
# (all) running; 2 usage.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
. "$here/lib.sh"
PATH="$PATH:/usr/sbin:/sbin"  # the daemons are in /usr/sbin

dir="${KEYBAKE_SLURM_DIR:-/tmp/keybake-slurm}"
case "$dir" in /*) ;; *) dir="$PWD/$dir" ;; esac
conf="$dir/slurm.conf"
socket="$dir/munge.socket"
daemons=(munged slurmctld slurmd)  # started in this order, stopped in the reverse one
up_wait=30                         # seconds start waits for the node to be idle

pid_file() { echo "$dir/run/$1.pid"; }
log_file() { echo "$dir/log/$1.log"; }

# running NAME: prints the pid of daemon NAME when its pid file names a live process called
# NAME (a pid reused by another program does not count, nor a zombie: where PID 1 is not an
# init, an exited daemon can stay one for a while); fails otherwise.
running() {
  local pid stat
  pid=$(cat "$(pid_file "$1")" 2>/dev/null) || return 1
  [[ "$pid" =~ ^[0-9]+$ ]] || return 1
  read -r stat <"/proc/$pid/stat" 2>/dev/null || return 1  # PID (COMM) STATE ...
  [[ "$stat" == "$pid ($1) "* ]] || return 1
  stat=${stat#"$pid ($1) "}
  [ "${stat%% *}" != Z ] || return 1
  echo "$pid"
}

env_line() { echo "export SLURM_CONF=$conf"; }

# cannot REASON: the daemons cannot run here. Shows the logs' tails, stops whatever this
# start got going, says REASON on the last line and exits 77.
cannot() {
  local name log
  for name in "${daemons[@]}"; do
    log=$(log_file "$name")
    [ -s "$log" ] && show_log "$log" 15
  done
  stop_daemons >/dev/null 2>&1 || true
  echo "keybake: slurm-local: cannot start Slurm: $1" >&2
  exit 77
}

# The TCP ports something listens on (IPv4 and IPv6), one a line.
listening_ports() {
  local f sl local_addr rest st
  for f in /proc/net/tcp /proc/net/tcp6; do
    [ -r "$f" ] || continue
    while read -r sl local_addr rest; do
      [ "$sl" = "sl" ] && continue
      read -r _ st _ <<<"$rest"
      [ "$st" = "0A" ] && echo $((16#${local_addr##*:}))
    done <"$f"
  done
  return 0
}

# Two consecutive free ports (slurmctld, slurmd) from 16817 up, away from a system Slurm's
# 6817/6818 ($KEYBAKE_SLURM_PORT: that one and the next, unchecked).
pick_ports() {
  local used p
  used=" $(listening_ports | tr '\n' ' ') "
  if [ -n "${KEYBAKE_SLURM_PORT:-}" ]; then
    echo "$KEYBAKE_SLURM_PORT"
    return
  fi
  for ((p = 16817; p < 17817; p += 2)); do
    if [[ "$used" != *" $p "* && "$used" != *" $((p + 1)) "* ]]; then
      echo "$p"
      return
    fi
  done
  return 1
}

write_conf() {
  local port=$1 cpus mem
  cpus=$(nproc)
  mem=$(awk '/^MemTotal:/ { print int($2 / 1024) }' /proc/meminfo)  # MiB, as slurmd counts
  cat >"$conf" <<EOF
# Written by scripts/slurm-local.sh start: a single-node Slurm for keybake's farm tests.
ClusterName=keybake-local
SlurmctldHost=localhost
SlurmctldPort=$port
SlurmdPort=$((port + 1))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$socket
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$(pid_file slurmctld)
SlurmdPidFile=$(pid_file slurmd)
SlurmctldLogFile=$(log_file slurmctld)
SlurmdLogFile=$(log_file slurmd)
# No cgroups: track a job's processes by parent pid, bind nothing.
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
MailProg=/bin/true
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
ReturnToService=2
# Take the node as configured here (a container may show its CPUs differently).
SlurmdParameters=config_overrides
# A finished job's record (squeue -t all, scontrol show job) is kept 5 s (Slurm 22.05: at
# least 2; 0 no longer means forever). sbatch --wait polls every 2 s while that is under
# MinJobAge/2 (the default 300: 2, 8, then every 32 s). Its exit code is the highest of the
# array elements whose records are still there at the end: an element that ended more than
# MinJobAge before the rest (a cancelled one) may no longer count.
MinJobAge=5
# scancel: SIGCONT + SIGTERM, then SIGKILL this many seconds later.
KillWait=15
NodeName=localhost NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$mem State=UNKNOWN
PartitionName=local Nodes=localhost Default=YES MaxTime=INFINITE State=UP
EOF
}

node_state() { SLURM_CONF="$conf" sinfo -h -n localhost -o %T 2>/dev/null | head -n 1; }

start() {
  [ "$(id -u)" -eq 0 ] ||
    cannot "not root (slurmd must run as root to start jobs; run as root)"
  local b missing=()
  for b in munged slurmctld slurmd sinfo squeue sbatch scancel; do
    command -v "$b" >/dev/null 2>&1 || missing+=("$b")
  done
  [ ${#missing[@]} -eq 0 ] ||
    cannot "not found: ${missing[*]} (install slurm-wlm and munge: scripts/install-test-deps.sh)"

  local all=1 name
  for name in "${daemons[@]}"; do running "$name" >/dev/null || all=0; done
  if [ "$all" -eq 1 ] && [ "$(node_state)" = idle ]; then
    step "slurm-local: already running in $dir"
    env_line
    return 0
  fi
  stop_daemons >/dev/null 2>&1 || true  # a half-started or stale one

  # A fresh cluster each time; the munge key is kept.
  mkdir -p "$dir" || cannot "cannot create $dir"
  chmod 0755 "$dir"  # munged: its socket directory searchable by all, writable by its owner only
  rm -rf "$dir/state" "$dir/spool" "$dir/log" "$dir/run" "$conf" "$socket"*
  mkdir -p "$dir/state" "$dir/spool" "$dir/log" "$dir/run"
  [ ${#socket} -lt 100 ] ||
    cannot "the munge socket path $socket is too long for a Unix socket: set KEYBAKE_SLURM_DIR to a shorter directory"

  step "slurm-local: munged (socket $socket)"
  if [ ! -s "$dir/munge.key" ]; then
    if command -v mungekey >/dev/null 2>&1; then
      mungekey --create --keyfile="$dir/munge.key" >/dev/null 2>&1 || cannot "mungekey could not create $dir/munge.key"
    else
      dd if=/dev/urandom of="$dir/munge.key" bs=1024 count=1 status=none
    fi
  fi
  chmod 0400 "$dir/munge.key"
  munged --socket="$socket" --key-file="$dir/munge.key" --pid-file="$(pid_file munged)" \
    --log-file="$(log_file munged)" --seed-file="$dir/munged.seed" >>"$(log_file munged)" 2>&1 ||
    cannot "munged did not start (exit $?)"

  local port
  port=$(pick_ports) || cannot "no two free TCP ports between 16817 and 17816"
  write_conf "$port"
  step "slurm-local: slurmctld and slurmd (ports $port, $((port + 1)); $conf)"
  export SLURM_CONF="$conf"
  slurmctld -f "$conf" >>"$(log_file slurmctld)" 2>&1 || cannot "slurmctld did not start (exit $?)"
  slurmd -f "$conf" -N localhost >>"$(log_file slurmd)" 2>&1 || cannot "slurmd did not start (exit $?)"

  local waited=0 state=""
  while :; do
    state=$(node_state)
    [ "$state" = idle ] && break
    for name in "${daemons[@]}"; do
      running "$name" >/dev/null || { sleep 1; running "$name" >/dev/null; } ||
        cannot "$name exited (see its log above: $(log_file "$name"))"
    done
    [ "$waited" -lt $((up_wait * 5)) ] ||
      cannot "node localhost not idle after ${up_wait} s (sinfo says: ${state:-nothing})"
    sleep 0.2
    waited=$((waited + 1))
  done
  step "slurm-local: node localhost idle ($(nproc) CPUs); to use it:"
  env_line
}

# Sends TERM to the daemons whose pid files name them (the reverse order of start), waits
# 10 s at most for each, then KILL.
stop_daemons() {
  local i name pid n
  for ((i = ${#daemons[@]} - 1; i >= 0; i--)); do
    name=${daemons[$i]}
    pid=$(running "$name") || { rm -f "$(pid_file "$name")"; continue; }
    kill -TERM "$pid" 2>/dev/null || true
    for ((n = 0; n < 50; n++)); do
      running "$name" >/dev/null || break
      sleep 0.2
    done
    if running "$name" >/dev/null; then
      step "slurm-local: $name ($pid) ignored SIGTERM for 10 s: SIGKILL"
      kill -KILL "$pid" 2>/dev/null || true
      sleep 0.2
    fi
    rm -f "$(pid_file "$name")"
    echo "stopped $name ($pid)"
  done
}

# The slurmstepd processes of this cluster's jobs (they carry this SLURM_CONF from slurmd),
# one pid a line.
our_stepds() {
  local p comm
  for p in /proc/[0-9]*; do
    comm=""
    read -r comm <"$p/comm" 2>/dev/null || continue
    [ "$comm" = slurmstepd ] || continue
    grep -qzxF "SLURM_CONF=$conf" "$p/environ" 2>/dev/null && echo "${p#/proc/}"
  done
  return 0
}

stop() {
  local jobs n pids
  if running slurmctld >/dev/null; then
    jobs=$(SLURM_CONF="$conf" squeue -h -o %A 2>/dev/null | sort -u | tr '\n' ' ')
    if [ -n "${jobs// /}" ]; then
      step "slurm-local: cancelling jobs $jobs"
      # shellcheck disable=SC2086  # one job id per word
      SLURM_CONF="$conf" scancel $jobs 2>/dev/null || true
      for ((n = 0; n < 100; n++)); do
        [ -z "$(SLURM_CONF="$conf" squeue -h -o %A 2>/dev/null)" ] && break
        sleep 0.2
      done
    fi
  fi
  stop_daemons | while read -r line; do step "slurm-local: $line"; done
  # A job step that outlived its slurmd (only when the cancel above did not end it).
  pids=$(our_stepds | tr '\n' ' ')
  if [ -n "${pids// /}" ]; then
    step "slurm-local: killing leftover slurmstepd $pids"
    # shellcheck disable=SC2086
    kill -KILL $pids 2>/dev/null || true
  fi
  local name left=()
  for name in "${daemons[@]}"; do running "$name" >/dev/null && left+=("$name"); done
  [ ${#left[@]} -eq 0 ] || die "still running after stop: ${left[*]}"
  step "slurm-local: stopped ($dir)"
}

status() {
  local name pid all=1
  for name in "${daemons[@]}"; do
    if pid=$(running "$name"); then
      echo "$name: running (pid $pid)"
    else
      echo "$name: not running"
      all=0
    fi
  done
  if running slurmctld >/dev/null; then
    SLURM_CONF="$conf" sinfo || true
    SLURM_CONF="$conf" squeue || true
  fi
  if [ "$all" -eq 1 ]; then
    env_line
    return 0
  fi
  return 3
}

case "${1:-}" in
  start) start ;;
  stop) stop ;;
  status) status ;;
  *) echo "usage: $0 start|stop|status   (run directory: \$KEYBAKE_SLURM_DIR, default /tmp/keybake-slurm)" >&2; exit 2 ;;
esac
