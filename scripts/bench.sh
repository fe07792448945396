#!/usr/bin/env bash
# Planner speed, measured: builds in Release, runs the Google Benchmark suite (bench/) with the
# paper-literal baseline, an end-to-end assembly of the 8,000-cube sponge and the peak memory of
# an 85,320-cube stage, and writes out/bench/results.json, results.csv and results.md.
#   scripts/bench.sh [OUT_DIR]
# Takes a few minutes; run it on a quiet machine (it uses both cores).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${1:-$root/out/bench}
mkdir -p "$out"
"$root/scripts/install_deps.sh"
"$root/scripts/build.sh" "$root/build" -DSWARMBUILD_BUILD_BENCHMARKS=ON
# Five runs of each benchmark, shuffled among the others' runs: the report keeps the fastest.
# The machine's speed drifts in phases of minutes, so runs side by side would share a phase.
"$root/build/bin/planner_bench" --benchmark_format=console --benchmark_repetitions=5 \
  --benchmark_enable_random_interleaving=true \
  --benchmark_out="$out/planner_bench.json" --benchmark_out_format=json
python3 "$root/scripts/bench_report.py" --binary "$root/build/bin/swarmbuild" \
  --bench-json "$out/planner_bench.json" --out "$out"
