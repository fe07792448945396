#!/usr/bin/env bash
# The profiles behind docs/performance.md, "Where the time goes": cachegrind's instruction count
# of one on-line assembly of the hand (S=40, N=4, quickest, one thread, no joint safety), and
# perf's time shares of the sponge's sampling benchmark. Needs valgrind and perf (not installed by
# install_deps.sh) and a build with the benchmarks (scripts/bench.sh makes one). Writes
# out/profile/cachegrind.out and out/profile/perf.data and prints both summaries.
#   scripts/profile.sh
set -euo pipefail
# shellcheck source=scripts/lib/swarmbuild_binary.sh
source "$(dirname "$0")/lib/swarmbuild_binary.sh"
out="$root/out/profile"
mkdir -p "$out"
for tool in valgrind perf; do
  command -v "$tool" >/dev/null || { echo "profile.sh: $tool is missing" >&2; exit 2; }
done
valgrind --tool=cachegrind --cache-sim=no --cachegrind-out-file="$out/cachegrind.out" \
  "$bin" assemble --shape hand --threads 1 --site-safety none --out "$out/hand" --force --quiet
cg_annotate "$out/cachegrind.out" | head -30
perf record -o "$out/perf.data" "$root/build/bin/planner_bench" \
  --benchmark_filter=sampling/sponge_8000 >/dev/null
perf report -i "$out/perf.data" --stdio | head -40
