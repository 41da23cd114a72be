#!/bin/bash
# A real Slurm job array over the shards of a campaign, on this machine (test
# MonteCarloCluster.SlurmJobArrayMatchesOneThread): starts munged, slurmctld and slurmd for this
# host (2 CPUs) from a generated slurm.conf, all under WORK with their own ports and socket,
# plans 12 runs in 3 shards, submits montecarlo_array.sbatch with `sbatch --array=0-2 --wait`,
# merges, compares summary.csv and aggregate.json with a 1-thread campaign, and stops the daemons.
# Exit 0: identical; 1: a failure; 77: Slurm or munge cannot start here (the reason on stdout).
# Usage: slurm_test.sh KOSMODYN SCENARIO WORK   (needs root, Debian's slurm-wlm and munge)
set -u
KOSMODYN=$1 SCENARIO=$2 WORK=$3
HERE=$(cd "$(dirname "$0")" && pwd)
skip() { echo "SKIP: $*"; exit 77; }
for exe in munged slurmctld slurmd sbatch; do
  command -v "$exe" >/dev/null 2>&1 || skip "$exe not found (Debian: apt-get install slurm-wlm munge)"
done
[ "$(id -u)" = 0 ] || skip "needs root to start slurmd"
rm -rf "$WORK" && mkdir -p "$WORK"/{state,spool,munge} || exit 1
D=$WORK
PIDS=()
cleanup() {
  for p in "${PIDS[@]}"; do kill "$p" 2>/dev/null; done
  sleep 0.5
  for p in "${PIDS[@]}"; do kill -9 "$p" 2>/dev/null; done
}
trap cleanup EXIT

# munge with its own socket, key copy and files (the system's munged, if any, is left alone).
KEY=$D/munge/munge.key
if [ -r /etc/munge/munge.key ]; then cp /etc/munge/munge.key "$KEY"; else dd if=/dev/urandom of="$KEY" bs=1 count=128 2>/dev/null; fi
chmod 600 "$KEY"
chmod 711 "$D/munge"
munged --force --foreground --socket="$D/munge/munge.socket" --key-file="$KEY" --pid-file="$D/munge/munged.pid" \
  --log-file="$D/munge/munged.log" --seed-file="$D/munge/munged.seed" >"$D/munge/munged.out" 2>&1 &
PIDS+=($!)
for _ in $(seq 50); do [ -S "$D/munge/munge.socket" ] && break; sleep 0.1; done
[ -S "$D/munge/munge.socket" ] || skip "munged did not start: $(tail -3 "$D/munge/munged.log" 2>/dev/null)"

HOST=$(hostname -s)
# Ports away from Slurm's 6817/6818, in case a real Slurm runs here.
PORT_CTL=$((17000 + RANDOM % 2000)); PORT_D=$((PORT_CTL + 1))
export SLURM_CONF=$D/slurm.conf
cat >"$SLURM_CONF" <<CONF
ClusterName=kosmodyntest
SlurmctldHost=$HOST
SlurmUser=root
SlurmdUser=root
SlurmctldPort=$PORT_CTL
SlurmdPort=$PORT_D
AuthType=auth/munge
AuthInfo=socket=$D/munge/munge.socket
CredType=cred/munge
StateSaveLocation=$D/state
SlurmdSpoolDir=$D/spool
SlurmctldPidFile=$D/slurmctld.pid
SlurmdPidFile=$D/slurmd.pid
SlurmctldLogFile=$D/slurmctld.log
SlurmdLogFile=$D/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
NodeName=$HOST CPUs=2 State=UNKNOWN
PartitionName=debug Nodes=ALL Default=YES MaxTime=INFINITE State=UP
CONF
slurmctld -D -c -f "$SLURM_CONF" >"$D/slurmctld.out" 2>&1 &
PIDS+=($!)
slurmd -D -f "$SLURM_CONF" -N "$HOST" >"$D/slurmd.out" 2>&1 &
PIDS+=($!)
up=
for _ in $(seq 100); do
  if sinfo -h -o "%t" 2>/dev/null | grep -qE "^(idle|mix|alloc)"; then up=1; break; fi
  sleep 0.3
done
[ -n "$up" ] || skip "slurmctld/slurmd did not bring node $HOST up in 30 s: $(tail -2 "$D/slurmctld.log" "$D/slurmd.log" 2>/dev/null | tr '\n' ' ')"
echo "slurm up on $HOST (ports $PORT_CTL/$PORT_D)"

fail() { echo "FAIL: $*"; exit 1; }
"$KOSMODYN" montecarlo "$SCENARIO" --runs 12 --out "$D/ref" >/dev/null || fail "reference campaign"
"$KOSMODYN" montecarlo plan "$SCENARIO" --runs 12 --shards 3 --out "$D/plan" || fail "plan"
cd "$D" || exit 1
PLAN=$D/plan KOSMODYN=$KOSMODYN timeout 120 sbatch --wait --array=0-2 "$HERE/montecarlo_array.sbatch" || {
  cat "$D"/slurm-*.out 2>/dev/null
  fail "sbatch --array=0-2 --wait"
}
cat "$D"/slurm-*.out
[ "$(ls "$D"/slurm-*_*.out | wc -l)" = 3 ] || fail "expected 3 array task outputs"
"$KOSMODYN" montecarlo merge "$D/plan" || fail "merge"
for f in summary.csv aggregate.json campaign.csv; do
  cmp "$D/ref/$f" "$D/plan/$f" || fail "$f of the Slurm array differs from the 1-thread campaign"
done
echo "OK: sbatch --array=0-2 over 3 shards, merged: summary.csv, aggregate.json and campaign.csv identical to 1 thread"
