#!/usr/bin/env bash
# The main job on a fresh machine: installs what is missing, builds, and runs a swarm of 100
# climbing robots building the built-in hand (OMPL routes, structure-cached sites, reports
# over LCM; the planner with S=40, N=4, quickest and joint site safety).
# Outputs go to out/hand/ (or the directory given as the first argument), with a picture of the
# finished hand (hand.png) and a video of its building (hand.mp4).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${1:-$root/out/hand}
"$root/scripts/install_deps.sh"
"$root/scripts/build.sh" "$root/build"
"$root/build/bin/swarmbuild" swarm --shape hand --robots 100 --samples 40 --sites 4 \
  --heuristic quickest --seed 1 --out "$out" --force
# What it looks like: the finished hand, and a short video of its building.
"$root/build/bin/swarmbuild" render "$out" --size 1280x720 --out "$out/hand.png"
"$root/build/bin/swarmbuild" animate "$out" --out "$out/hand.mp4" --fps 12 --duration 6 \
  --size 960x540 --quiet
echo "picture: $out/hand.png; video: $out/hand.mp4"
