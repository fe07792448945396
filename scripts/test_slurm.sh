#!/usr/bin/env bash
# The sweep's Slurm path, for real: brings up a one-node Slurm cluster on this machine (munge,
# slurmctld, slurmd; Debian's packages; all state in a temporary folder, ports 16817-16818),
# runs experiments/ci-tiny.yaml through it with `scripts/sweep.sh --profile slurm`, checks that
# every run went through Slurm (a job id in its manifest) and that the results equal those of a
# local run of the same file (each run's events.lcm and placements.csv byte for byte, and
# runs.csv less its wall-clock columns), then takes the cluster down.
#   scripts/test_slurm.sh [BINARY]
# Skips (exit 77, with the reason) where the daemons cannot start: not root, a package
# missing, or a daemon that does not come up.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
binary=$(realpath "${1:-$root/build/bin/swarmbuild}")
py=/usr/bin/python3
skip() {
  echo "SKIP: $*"
  exit 77
}
[ -x "$binary" ] || { echo "test_slurm: no program at $binary (build first)" >&2; exit 2; }
[ "$(id -u)" -eq 0 ] || skip "needs root to start munged, slurmctld and slurmd"
for tool in munged mungekey slurmctld slurmd sbatch squeue scontrol sinfo snakemake; do
  command -v "$tool" >/dev/null || skip "$tool is missing (scripts/install_deps.sh installs it)"
done

tmp=$(mktemp -d /tmp/test-slurm.XXXXXX)
chmod 755 "$tmp"
node=$(hostname -s)
cpus=$(nproc)
mem=$(($(awk '/MemTotal/ {print $2}' /proc/meminfo) / 1024 / 2))
down() {
  for pid_file in "$tmp/slurmd.pid" "$tmp/slurmctld.pid" "$tmp/munged.pid"; do
    if [ -s "$pid_file" ]; then kill "$(cat "$pid_file")" 2>/dev/null || true; fi
  done
  sleep 1
  for pid_file in "$tmp/slurmd.pid" "$tmp/slurmctld.pid" "$tmp/munged.pid"; do
    if [ -s "$pid_file" ]; then kill -KILL "$(cat "$pid_file")" 2>/dev/null || true; fi
  done
  rm -rf "$tmp"
}
trap down EXIT

# munge: its own key, socket and files.
mkdir -p "$tmp/munge" "$tmp/state" "$tmp/spool"
chmod 700 "$tmp/munge"
mungekey --create --keyfile="$tmp/munge/munge.key" >/dev/null 2>&1 ||
  skip "mungekey could not make a key"
munged --force --key-file="$tmp/munge/munge.key" --socket="$tmp/munge/munge.socket" \
  --pid-file="$tmp/munged.pid" --log-file="$tmp/munged.log" --seed-file="$tmp/munge/seed" \
  2>"$tmp/munged.err" || skip "munged did not start: $(tail -1 "$tmp/munged.err")"

cat >"$tmp/slurm.conf" <<EOF
ClusterName=sweeptest
SlurmctldHost=$node
SlurmUser=root
SlurmdUser=root
SlurmctldPort=16817
SlurmdPort=16818
AuthType=auth/munge
AuthInfo=socket=$tmp/munge/munge.socket
CredType=cred/munge
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/slurmctld.log
SlurmdLogFile=$tmp/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
MinJobAge=600
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
NodeName=$node CPUs=$cpus RealMemory=$mem State=UNKNOWN
PartitionName=sweep Nodes=$node Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF=$tmp/slurm.conf
slurmctld -f "$tmp/slurm.conf" 2>"$tmp/slurmctld.err" ||
  skip "slurmctld did not start: $(tail -1 "$tmp/slurmctld.err")"
slurmd -f "$tmp/slurm.conf" 2>"$tmp/slurmd.err" ||
  skip "slurmd did not start: $(tail -1 "$tmp/slurmd.err")"
up=0
for _ in $(seq 1 60); do
  if sinfo -h -N -o "%T" 2>/dev/null | grep -qE "^(idle|mixed|allocated)"; then
    up=1
    break
  fi
  sleep 0.5
done
[ $up -eq 1 ] || skip "the node did not come up in 30 s: $(sinfo -h -N -o '%T %E' 2>&1 |
  head -1); slurmd: $(tail -1 "$tmp/slurmd.log" 2>/dev/null)"
echo "test_slurm: a one-node Slurm is up: $(sinfo -h -o '%P %D %C %T')"

passed=0
failed=0
check() {
  local what=$1
  shift
  if "$@"; then
    echo "ok: $what"
    passed=$((passed + 1))
  else
    echo "FAILED: $what"
    failed=$((failed + 1))
  fi
}

exp=$root/experiments/ci-tiny.yaml
code=0
"$root/scripts/sweep.sh" "$exp" --out "$tmp/slurm-run" --binary "$binary" --profile slurm \
  --jobs 4 >"$tmp/slurm-run.out" 2>&1 || code=$?
check "the sweep through Slurm exits 0" [ "$code" -eq 0 ]
[ "$code" -eq 0 ] || tail -20 "$tmp/slurm-run.out" "$tmp/slurm-run/snakemake.log" || true
code=0
"$root/scripts/sweep.sh" "$exp" --out "$tmp/local-run" --binary "$binary" --jobs 2 \
  >"$tmp/local-run.out" 2>&1 || code=$?
check "the same sweep locally exits 0" [ "$code" -eq 0 ]

check "every Slurm run has a Slurm job id in its manifest and status" [ "$("$py" -c "
import glob, json
m = [json.load(open(f))['slurm_job_id'] for f in glob.glob('$tmp/slurm-run/runs/*/seed-*/manifest.json')]
s = [json.load(open(f))['slurm_job_id'] for f in glob.glob('$tmp/slurm-run/runs/*/seed-*.status.json')]
print(len(m), all(m), len(s), all(s))")" = "4 True 4 True" ]
check "no local run has one" [ "$("$py" -c "
import glob, json
print(any(json.load(open(f))['slurm_job_id'] for f in glob.glob('$tmp/local-run/runs/*/seed-*/manifest.json')))")" = False ]
same=1
for f in "$tmp"/local-run/runs/*/seed-*/events.lcm "$tmp"/local-run/runs/*/seed-*/placements.csv; do
  cmp -s "$f" "$tmp/slurm-run/${f#"$tmp"/local-run/}" || same=0
done
check "each run's events.lcm and placements.csv equal the local run's" [ $same -eq 1 ]
check "runs.csv equals the local one, less wall-clock columns" [ "$("$py" -c "
import pandas
a = pandas.read_csv('$tmp/slurm-run/runs.csv'); b = pandas.read_csv('$tmp/local-run/runs.csv')
clock = [c for c in a.columns if 'wall' in c or 'speedup' in c or '_ms.' in c
         or c in ('cpu_seconds', 'peak_rss_mib')]
print(a.drop(columns=clock).equals(b.drop(columns=clock)))")" = True ]
echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
