#!/usr/bin/env bash
# Time per 1920x1080 picture of `swarmbuild render` (the README's figures): one `assemble` run
# of each shape (seed 1), then REPEATS renders of its last moment; prints the median time the
# program reports for building the scene and rendering it, and the whole command's wall time.
# A shape written SHAPE=built is a run that starts with the whole shape built (`assemble
# --assembled SHAPE`), for shapes too large to assemble here in a minute.
#   scripts/render_bench.sh [REPEATS] [SHAPE...]     defaults: 3, hand sponge:3 pyramid:79=built
set -euo pipefail
# shellcheck source=scripts/lib/swarmbuild_binary.sh
source "$(dirname "$0")/lib/swarmbuild_binary.sh"
repeats=${1:-3}
shift || true
shapes=("$@")
[ ${#shapes[@]} -gt 0 ] || shapes=(hand sponge:3 pyramid:79=built)
work="$root/out/render-bench"
mkdir -p "$work"
printf '| shape | cubes | render (s, median of %s) | whole command (s) |\n|---|---:|---:|---:|\n' "$repeats"
for shape in "${shapes[@]}"; do
  run="$work/${shape//[:=]/-}"
  if [ ! -f "$run/events.lcm" ]; then
    if [[ $shape == *=built ]]; then
      "$bin" assemble --shape "${shape%=built}" --assembled "${shape%=built}" --seed 1 -q \
        --out "$run" >/dev/null
    else
      "$bin" assemble --shape "$shape" --seed 1 -q --out "$run" >/dev/null
    fi
  fi
  renders=() walls=()
  for _ in $(seq "$repeats"); do
    start=$(date +%s.%N)
    line=$("$bin" render "$run" --size 1920x1080 --out "$run/frame.png" | tail -1)
    end=$(date +%s.%N)
    renders+=("$(sed -E 's/.*, ([0-9.]+) s to build and render.*/\1/' <<<"$line")")
    walls+=("$(awk -v a="$start" -v b="$end" 'BEGIN {print b - a}')")
  done
  median() { printf '%s\n' "$@" | sort -g | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }
  cubes=$("$bin" render "$run" --size 16x16 --out "$run/tiny.png" | head -1 |
          sed -E 's/.*: [0-9]+ of ([0-9]+) cubes.*/\1/')
  printf '| %s | %s | %.2f | %.2f |\n' "$shape" "$cubes" "$(median "${renders[@]}")" \
    "$(median "${walls[@]}")"
done
