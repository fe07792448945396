#!/usr/bin/env bash
# The failure that joint site safety prevents: experiments/site-safety-stress.yaml's setting with
# `site-safety: none`, on the smaller grid (robots 10 and 100, delays 0.5 and 5 s, losses 0 and
# 0.3), its `require` dropped (dead states are the result). Writes the experiment file to
# out/site-safety-none.yaml, sweeps it into out/sweeps/site-safety-none and prints `name=value`
# lines for docs/site-safety.md: runs, dead runs, completed runs.
#   scripts/site_safety_none_study.sh [--jobs J]
set -euo pipefail
cd "$(dirname "$0")/.."
mkdir -p out
sed -n '/^seeds:/p' experiments/site-safety-stress.yaml >out/site-safety-none.seeds
cat >out/site-safety-none.yaml <<YAML
name: site-safety-none
command: async
$(cat out/site-safety-none.seeds)
fixed:
  duplication: 0.1
  robot-failure-rate: 0.5
  site-safety: none
grid:
  robots: [10, 100]
  message-delay: [0.5, 5]
  message-loss: [0, 0.3]
  shape: [wall, arch, hand]
results: [dead_states, time_per_cube, completion_rate]
YAML
rm out/site-safety-none.seeds
# Exit 1 (a run failed its checks) still writes the results; 2 is a bad file or flag.
code=0
scripts/sweep.sh out/site-safety-none.yaml "$@" >/dev/null 2>&1 || code=$?
[ "$code" -le 1 ] || exit "$code"
python3 - out/sweeps/site-safety-none/runs.csv <<'PY'
import csv, sys
runs = list(csv.DictReader(open(sys.argv[1], newline="")))
dead = sum(float(r["dead_states"] or 0) > 0 for r in runs)
print(f"dead={dead} of {len(runs)} runs")
print(f"completed=only {sum(r['complete'] == 'True' for r in runs)} completed")
PY
