#!/usr/bin/env bash
# The planner node and reporters as separate processes over LCM udpm, recorded by lcm-logger,
# all inside a network namespace of their own (its own loopback with the multicast route), so
# that no traffic leaves the machine. Needs root (ip netns) and a built build/bin/swarmbuild.
#
#   scripts/bus_demo.sh [SHAPE] [REPORTERS] [OUT]     default: wall 1 out/bus_demo
#
# With one reporter the run is the same as `swarmbuild assemble --shape SHAPE --seed 1`. With
# more, they answer each site set independently (asynchronous deposits): watch the counters of
# reports for cells already full, and the planner's status. Afterwards:
#   build/bin/swarmbuild replay OUT/planner/events.lcm --check   (the planner's own log)
#   build/bin/swarmbuild replay OUT/recording.lcm                (what lcm-logger recorded)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
shape=${1:-wall}
reporters=${2:-1}
out=${3:-$root/out/bus_demo}
bin=${SWARMBUILD:-$root/build/bin/swarmbuild}
url="udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304"
[ -x "$bin" ] || { echo "bus_demo.sh: no $bin (build first: scripts/build.sh)" >&2; exit 1; }
[ "$(id -u)" -eq 0 ] || { echo "bus_demo.sh: needs root for ip netns" >&2; exit 1; }
command -v lcm-logger >/dev/null || { echo "bus_demo.sh: needs lcm-logger (liblcm-bin)" >&2; exit 1; }

ns="swarmbuild_demo_$$"
pids=()
cleanup() {
  for pid in "${pids[@]}"; do kill "$pid" 2>/dev/null || true; done
  ip netns del "$ns" 2>/dev/null || true
}
trap cleanup EXIT
ip netns add "$ns"
ip netns exec "$ns" ip link set lo up
ip netns exec "$ns" ip route add 224.0.0.0/4 dev lo

rm -rf "$out" && mkdir -p "$out"
# Started directly (not through a function) so that $! is the program's own pid.
ip netns exec "$ns" lcm-logger --quiet --force --lcm-url="$url" "$out/recording.lcm" &
logger=$!
pids+=("$logger")
sleep 0.5  # lcm-logger has no "ready" signal; it must listen before the planner starts
for i in $(seq 1 "$reporters"); do
  ip netns exec "$ns" "$bin" report --lcm-url "$url" --name "reporter$i" --seed "$i" --max-idle 10 \
    >"$out/reporter$i.txt" 2>&1 &
  pids+=("$!")
done
status=0
ip netns exec "$ns" "$bin" planner --shape "$shape" --seed 1 --lcm-url "$url" --until-complete \
  --max-idle 10 --republish 0.2 --out "$out/planner" || status=$?
sleep 0.5  # the reporters see the last site set and stop; lcm-logger writes what it has
kill -TERM "$logger"  # (background jobs of a script ignore SIGINT)
wait "$logger" 2>/dev/null || true
cat "$out"/reporter*.txt
echo "recorded: $out/recording.lcm ($(stat -c %s "$out/recording.lcm") bytes)"
# 3: a dead state. With several reporters that answer the same site sets, two individually
# safe sites can be jointly fatal (DESIGN.md section 3): what safe promotion must prevent.
exit $status
