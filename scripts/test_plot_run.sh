#!/usr/bin/env bash
# Test of scripts/plot_run.py with the real program: an assemble run and a swarm run plotted,
# every PNG that applies written as an 800x500 picture, the swarm-only plots skipped for the
# assemble run with a line saying so, and a directory without a log refused (exit 2).
#   scripts/test_plot_run.sh [BINARY]   (ctest: plot_run)
# Exit 77 (ctest: skipped) when Debian's python3 matplotlib or pandas is missing.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
binary=$(realpath "${1:-$root/build/bin/swarmbuild}")
py=/usr/bin/python3
[ -x "$binary" ] || { echo "test_plot_run: no program at $binary (build first)" >&2; exit 2; }
if ! "$py" -c "import pandas, matplotlib" 2>/dev/null; then
  echo "SKIP: Debian's python3-pandas or -matplotlib is missing (scripts/install_deps.sh)"
  exit 77
fi
tmp=$(mktemp -d "${TMPDIR:-/tmp}/test-plot-run.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
failed=0
fail() { echo "FAIL: $*"; failed=$((failed + 1)); }

# Width and height of a PNG, from its IHDR chunk; "" when the file is not a PNG.
png_size() {
  "$py" - "$1" <<'PY'
import struct, sys
data = open(sys.argv[1], "rb").read(24)
if data[:8] == b"\x89PNG\r\n\x1a\n" and data[12:16] == b"IHDR":
    print("%dx%d" % struct.unpack(">II", data[16:24]))
PY
}

check_pngs() {  # DIR NAME...
  local dir=$1
  shift
  for name in "$@"; do
    if [ ! -f "$dir/$name" ]; then
      fail "$dir/$name not written"
    elif [ "$(png_size "$dir/$name")" != 800x500 ]; then
      fail "$dir/$name: $(png_size "$dir/$name") is not an 800x500 PNG"
    else
      echo "ok: $dir/$name 800x500"
    fi
  done
}

"$binary" assemble --shape wall --seed 1 --out "$tmp/a" -q >/dev/null
"$binary" swarm --shape wall --robots 6 --seed 1 --out "$tmp/s" -q >/dev/null

SWARMBUILD=$binary "$py" "$root/scripts/plot_run.py" "$tmp/a" >"$tmp/a.txt"
cat "$tmp/a.txt"
check_pngs "$tmp/a/plots" cubes.png sites.png configurations.png
for name in robots_by_mode.png robots.png messages.png planning_times.png; do
  grep -q "^skipped $name: for swarm runs only" "$tmp/a.txt" || fail "assemble: no skip line for $name"
  [ ! -e "$tmp/a/plots/$name" ] || fail "assemble: $name written"
done

SWARMBUILD=$binary "$py" "$root/scripts/plot_run.py" "$tmp/s" --out "$tmp/splots" >"$tmp/s.txt"
cat "$tmp/s.txt"
check_pngs "$tmp/splots" cubes.png sites.png configurations.png robots.png messages.png \
  planning_times.png
# Robots by mode: drawn when the log holds robot states, else skipped with a line.
if ! grep -q "^skipped robots_by_mode.png: the log holds no robot states" "$tmp/s.txt"; then
  check_pngs "$tmp/splots" robots_by_mode.png
fi

mkdir "$tmp/none"
code=0
SWARMBUILD=$binary "$py" "$root/scripts/plot_run.py" "$tmp/none" 2>"$tmp/err.txt" || code=$?
[ "$code" = 2 ] || fail "a directory without a log: exit $code, expected 2"
grep -q "no events.lcm" "$tmp/err.txt" || fail "a directory without a log: $(cat "$tmp/err.txt")"

[ "$failed" = 0 ] || { echo "test_plot_run: $failed failed"; exit 1; }
echo "test_plot_run: all passed"
