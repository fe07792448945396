#!/usr/bin/env bash
# Speed of `swarmbuild fluidic` on a planar disk of about 200 cubes (radius 8, 208 cubes,
# written to out/fluidic-bench/disk200.xyz): REPEATS runs with seeds 1.. and the defaults
# (20 free modules); prints simulated time, Box2D steps, wall and CPU seconds, and the speed-up
# over simulated time per wall second and per CPU second (the CPU figure is the one a loaded,
# shared machine does not distort).
#   scripts/fluidic_bench.sh [REPEATS] [extra fluidic flags...]     default: 3
set -euo pipefail
# shellcheck source=scripts/lib/swarmbuild_binary.sh
source "$(dirname "$0")/lib/swarmbuild_binary.sh"
repeats=${1:-3}
shift || true
work="$root/out/fluidic-bench"
mkdir -p "$work"
python3 - "$work/disk200.xyz" <<'PY'
import sys
r = 8.0
cells = [(x, y) for x in range(-9, 10) for y in range(-9, 10)
         if (x + 0.5) ** 2 + (y + 0.5) ** 2 <= r * r]
with open(sys.argv[1], "w") as f:
    f.write("# name: disk200\n# description: planar disk of radius 8 (fluidic_bench.sh)\n")
    for x, y in cells:
        f.write(f"{x + 9} {y + 9} 0\n")
PY
printf '| seed | cubes | simulated s | Box2D steps | wall s | CPU s | speed-up (wall) | speed-up (CPU) |\n'
printf '|---:|---:|---:|---:|---:|---:|---:|---:|\n'
for seed in $(seq "$repeats"); do
  run="$work/seed$seed"
  /usr/bin/time -f '%U %S' -o "$work/time$seed" \
    "$bin" fluidic --shape "$work/disk200.xyz" --seed "$seed" -q --force --out "$run" "$@" >/dev/null
  python3 - "$run/summary.json" "$work/time$seed" "$seed" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
user, system = (float(v) for v in open(sys.argv[2]).read().split())
cpu = user + system
print(f"| {sys.argv[3]} | {s['placed']} | {s['total_time']:.1f} | {s['physics_steps']} | "
      f"{s['wall_seconds']:.2f} | {cpu:.2f} | {s['speedup']:.0f} | {s['total_time'] / cpu:.0f} |")
PY
done
