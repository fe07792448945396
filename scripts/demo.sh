#!/usr/bin/env bash
# The main job on a fresh machine: installs what is missing, builds, and runs an on-line
# assembly of the built-in hand (the paper's section 6.1 run: S=40, N=4, quickest).
# Outputs go to out/hand/ (or the directory given as the first argument).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${1:-$root/out/hand}
"$root/scripts/install_deps.sh"
"$root/scripts/build.sh" "$root/build"
"$root/build/bin/swarmbuild" assemble --shape hand --samples 40 --sites 4 \
  --heuristic quickest --rates experimental --seed 1 --out "$out"
