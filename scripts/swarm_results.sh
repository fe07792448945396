#!/usr/bin/env bash
# The swarm studies of docs/swarm-results.md: runs the five experiment files through the sweep
# workflow (a second call runs only what is missing or failed) and writes the page from their
# summary.csv. About ten minutes of wall time with --jobs 2 on this project's 2-core machine.
#   scripts/swarm_results.sh [--jobs J] [--doc FILE]
# --doc writes the page to FILE instead (scripts/check_docs.sh --all compares it with the page);
# the other flags go to scripts/sweep.sh.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
doc=docs/swarm-results.md
sweep_flags=()
while [ $# -gt 0 ]; do
  case "$1" in
    --doc)
      [ $# -ge 2 ] || { echo "swarm_results: error: --doc: expected a file name" >&2; exit 2; }
      doc=$2
      shift 2
      ;;
    *)
      sweep_flags+=("$1")
      shift
      ;;
  esac
done
for e in swarm-robots swarm-robots-pyramid swarm-loss swarm-delay swarm-failures; do
  scripts/sweep.sh "experiments/$e.yaml" --threads 1 ${sweep_flags[@]+"${sweep_flags[@]}"}
done
py=/usr/bin/python3
[ -x "$py" ] || py=python3
"$py" scripts/swarm_results.py --out "$doc"
