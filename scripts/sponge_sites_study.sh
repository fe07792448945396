#!/usr/bin/env bash
# More sites for 1,000 robots on the 8,000-cube sponge (docs/swarm.md, Figures): one `swarm` run
# (the waiting controller, joint site safety, seed 1) for each N in 4, 16 and 64 sites with
# S = 10 N samples, into out/sponge-sites/N-<N>. Prints the docs' table of the runs' own figures,
# or with --timings the CPU seconds and peak memory that /usr/bin/time -v measured. Runs that
# are already there are not run again (their time.txt is kept); takes tens of minutes.
#   scripts/sponge_sites_study.sh [--timings]
set -euo pipefail
# shellcheck source=scripts/lib/swarmbuild_binary.sh
source "$(dirname "$0")/lib/swarmbuild_binary.sh"
work="$root/out/sponge-sites"
for n in 4 16 64; do
  run="$work/N-$n"
  if [ ! -f "$run/summary.json" ] || [ ! -f "$run/time.txt" ]; then
    mkdir -p "$run"
    /usr/bin/time -v -o "$run/time.txt" "$bin" swarm --shape sponge:3 --robots 1000 --sites "$n" \
      --samples $((10 * n)) --threads 1 --seed 1 --out "$run" --force >/dev/null
  fi
done
if [ "${1:-}" = --timings ]; then
  echo "| sites N | CPU s | peak memory |"
  echo "|---:|---:|---:|"
  for n in 4 16 64; do
    awk -v n="$n" -F': ' '/User time/ {u = $2} /System time/ {s = $2}
      /Maximum resident/ {m = $2} END {printf "| %d | %.0f | %.0f MiB |\n", n, u + s, m / 1024}' \
      "$work/N-$n/time.txt"
  done
  exit 0
fi
echo "| sites N | samples S | complete | simulated s | s per cube | most on the lattice | give-ups |"
echo "|---:|---:|---|---:|---:|---:|---:|"
for n in 4 16 64; do
  "$root/scripts/summary_values.py" "$work/N-$n" \
    'row=| {sites} | {samples} | {"yes" if complete else "no"} | {total_time:,.1f} | {time_per_cube:.2f} | {max_robots_on_lattice} | {give_ups:,} |' |
    sed 's/^row=//'
done
