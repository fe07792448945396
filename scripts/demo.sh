#!/usr/bin/env bash
# The main job on a fresh machine: installs what is missing, builds, and runs a swarm of 100
# climbing robots building the built-in hand (OMPL routes, structure-cached sites, reports
# over LCM; the planner with S=40, N=4, quickest and joint site safety).
# Outputs go to out/hand/ (or the directory given as the first argument).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${1:-$root/out/hand}
"$root/scripts/install_deps.sh"
"$root/scripts/build.sh" "$root/build"
"$root/build/bin/swarmbuild" swarm --shape hand --robots 100 --samples 40 --sites 4 \
  --heuristic quickest --seed 1 --out "$out" --force
