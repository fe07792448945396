#!/usr/bin/env bash
# The swarm studies of docs/swarm-results.md: runs the four experiment files through the sweep
# workflow (a second call runs only what is missing or failed) and writes the page from their
# summary.csv. About an hour of wall time with --jobs 2 on this project's 2-core machine.
#   scripts/swarm_results.sh [--jobs J]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
for e in swarm-robots swarm-robots-pyramid swarm-loss swarm-delay; do
  scripts/sweep.sh "experiments/$e.yaml" --threads 1 "$@"
done
py=/usr/bin/python3
[ -x "$py" ] || py=python3
"$py" scripts/swarm_results.py
