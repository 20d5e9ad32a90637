#!/usr/bin/env bash
# `graspq dataset` on a REAL single-node Slurm started by this test: munged (as user munge), slurmctld and
# slurmd with a minimal slurm.conf in a temporary directory (localhost ports, proctrack/linuxproc, task/none,
# select/cons_tres). A 4-task array over data/datasets/bundled_small.json; one task is cancelled mid-run
# (during a job), `graspq dataset status` names the array index to resubmit, it is resubmitted, the directory
# is merged, and the merged grasp arrays must equal byte for byte those of a local single-process run.
# Everything it started is stopped on exit, also on failure. Exit 77 (CTest: skipped) when not root or when
# Slurm / munge are not installed.
#
# Usage: slurm_test.sh GRASPQ MANIFEST COMPARE_PY
set -euo pipefail
graspq="$1" manifest="$2" compare="$3"
py=/usr/bin/python3

skip() { echo "SKIPPED: $*"; exit 77; }
[ "$(id -u)" = 0 ] || skip "needs root (slurmd runs jobs as their user; munged runs as user munge)"
for tool in munged slurmctld slurmd sbatch squeue scancel sinfo runuser; do
  command -v "$tool" >/dev/null 2>&1 || skip "$tool not found (scripts/install-deps.sh installs slurm-wlm and munge)"
done
id munge >/dev/null 2>&1 || skip "no user munge (Debian's munge package creates it)"
"$py" -c "import h5py" 2>/dev/null || skip "python3-h5py missing"

tmp="$(mktemp -d /tmp/graspq_slurm_XXXXXX)"
chmod 755 "$tmp"
pids=()
cleanup() {
  local rc=$?
  if [ -n "${SLURM_CONF:-}" ] && [ -f "$SLURM_CONF" ]; then scancel --quiet --full "--name=graspq-bundled-small" 2>/dev/null || true; fi
  for ((i = ${#pids[@]} - 1; i >= 0; i--)); do kill "${pids[i]}" 2>/dev/null || true; done
  for p in "${pids[@]}"; do
    for _ in $(seq 50); do kill -0 "$p" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$p" 2>/dev/null || true
  done
  if [ $rc -ne 0 ] && [ $rc -ne 77 ]; then
    for f in "$tmp"/slurm/*.log "$tmp"/slurm/*.out "$tmp"/munge/munged.log "$tmp"/ds/slurm/*.out; do
      [ -f "$f" ] && { echo "---- $f"; tail -n 30 "$f"; }
    done
  fi
  rm -rf "$tmp"
  exit $rc
}
trap cleanup EXIT
trap 'exit 1' INT TERM

# Free localhost ports for slurmctld and slurmd.
read -r ctld_port slurmd_port < <("$py" -c '
import socket
s = [socket.socket() for _ in range(2)]
for x in s: x.bind(("127.0.0.1", 0))
print(*[x.getsockname()[1] for x in s])')

# munge: its own key, socket and files, owned by munge.
mkdir -p "$tmp/munge"
dd if=/dev/urandom of="$tmp/munge/munge.key" bs=1024 count=1 status=none
chown -R munge:munge "$tmp/munge"
chmod 700 "$tmp/munge"
chmod 400 "$tmp/munge/munge.key"
socket="$tmp/munge/munge.socket"
runuser -u munge -- munged --foreground --force --key-file="$tmp/munge/munge.key" --socket="$socket" \
  --pid-file="$tmp/munge/munged.pid" --log-file="$tmp/munge/munged.log" --seed-file="$tmp/munge/munged.seed" \
  >/dev/null 2>&1 &
pids+=($!)
for _ in $(seq 100); do [ -S "$socket" ] && break; sleep 0.1; done
[ -S "$socket" ] || { echo "munged did not start"; exit 1; }

# Slurm: a minimal single-node cluster.
mkdir -p "$tmp/slurm/state" "$tmp/slurm/spool"
export SLURM_CONF="$tmp/slurm/slurm.conf"
cat > "$SLURM_CONF" <<EOF
ClusterName=graspqtest
SlurmctldHost=localhost(127.0.0.1)
SlurmUser=root
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$socket
StateSaveLocation=$tmp/slurm/state
SlurmdSpoolDir=$tmp/slurm/spool
SlurmctldPidFile=$tmp/slurm/slurmctld.pid
SlurmdPidFile=$tmp/slurm/slurmd.pid
SlurmctldLogFile=$tmp/slurm/slurmctld.log
SlurmdLogFile=$tmp/slurm/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
ReturnToService=2
SlurmdParameters=config_overrides
SlurmdTimeout=30
InactiveLimit=0
KillWait=2
NodeName=graspqnode NodeAddr=127.0.0.1 NodeHostname=localhost CPUs=4 RealMemory=1000 State=UNKNOWN
PartitionName=test Nodes=graspqnode Default=YES MaxTime=INFINITE State=UP
EOF
slurmctld -D -i -f "$SLURM_CONF" >"$tmp/slurm/slurmctld.out" 2>&1 &
pids+=($!)
slurmd -D -N graspqnode -f "$SLURM_CONF" >"$tmp/slurm/slurmd.out" 2>&1 &
pids+=($!)
for _ in $(seq 150); do
  state="$(sinfo -h -n graspqnode -o %t 2>/dev/null || true)"
  [ "$state" = idle ] && break
  sleep 0.2
done
[ "$state" = idle ] || { echo "slurm node not idle (state '$state')"; sinfo -R || true; exit 1; }
echo "slurm up: slurmctld :$ctld_port, slurmd :$slurmd_port"

# The reference: a local single-process run of the same manifest.
"$graspq" dataset plan "$manifest" --out "$tmp/local" --threads 1 >/dev/null 2>"$tmp/local.log"
"$graspq" dataset merge "$tmp/local" --out "$tmp/local.h5" >/dev/null

# The tasks run graspq through a wrapper that holds each job for 2 s before writing its file, so that a
# task can be cancelled in the middle of a job.
cat > "$tmp/graspq_slow" <<EOF
#!/bin/bash
exec '$graspq' "\$@" --test-delay 2
EOF
chmod 755 "$tmp/graspq_slow"
job_id="$("$graspq" dataset slurm "$manifest" --out "$tmp/ds" --tasks 4 --submit --graspq "$tmp/graspq_slow" |
          "$py" -c 'import json, sys; print(json.load(sys.stdin)["job_id"])')"
echo "submitted array job $job_id"

# Task 1 holds jobs 1 and 5 (index mod 4 = 1): once job 1's file is there, job 5 is running; cancel the task.
first="$tmp/ds/jobs/sphere_r40mm__adaptive_gripper_3f.h5"
killed="$tmp/ds/jobs/cylinder__adaptive_gripper_3f.h5"
for _ in $(seq 300); do [ -f "$first" ] && break; sleep 0.1; done
[ -f "$first" ] || { echo "task 1 never wrote its first job"; squeue || true; exit 1; }
scancel "${job_id}_1"
for _ in $(seq 300); do [ -z "$(squeue -h -j "$job_id" 2>/dev/null)" ] && break; sleep 0.2; done
[ -z "$(squeue -h -j "$job_id" 2>/dev/null)" ] || { echo "array did not finish"; squeue; exit 1; }
[ ! -e "$killed" ] || { echo "the cancelled job left a file $killed"; exit 1; }

status_rc=0
status="$("$graspq" dataset status "$tmp/ds")" || status_rc=$?
[ $status_rc = 3 ] || { echo "status after the cancel: exit $status_rc (expected 3)"; echo "$status"; exit 1; }
indices="$(echo "$status" | "$py" -c 'import json, sys; print(",".join(map(str, json.load(sys.stdin)["resubmit_array_indices"])))')"
[ "$indices" = 1 ] || { echo "resubmit indices '$indices', expected 1"; echo "$status"; exit 1; }
if "$graspq" dataset merge "$tmp/ds" --out "$tmp/slurm.h5" 2>"$tmp/merge.err"; then
  echo "merge of an incomplete dataset succeeded"; exit 1
fi
grep -q "job 'cylinder__adaptive_gripper_3f' (index 5) is missing" "$tmp/merge.err" || { cat "$tmp/merge.err"; exit 1; }

# Resubmit only what status says, wait, merge, compare.
resub="$(sbatch --parsable --array="$indices" "$tmp/ds/slurm/dataset.sbatch")"
resub="${resub%%;*}"
echo "resubmitted array index $indices as job $resub"
for _ in $(seq 300); do [ -z "$(squeue -h -j "$resub" 2>/dev/null)" ] && break; sleep 0.2; done
"$graspq" dataset status "$tmp/ds" >/dev/null || { echo "dataset incomplete after the resubmit"; "$graspq" dataset status "$tmp/ds" --format table; exit 1; }
"$graspq" dataset merge "$tmp/ds" --out "$tmp/slurm.h5" >/dev/null
"$py" "$compare" "$tmp/local.h5" "$tmp/slurm.h5"
echo "PASS: slurm array (one task cancelled, resubmitted) == local run, byte for byte"
