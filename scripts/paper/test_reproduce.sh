#!/usr/bin/env bash
# ctest paper_tiny: scripts/reproduce_paper.sh --tiny (2 runs per condition, small shapes) into a
# scratch directory; checks that the markdown has every claim's section, a verdict in each, the
# plots, no calibrated row in Fig. 12 (its runs leave those columns empty), and that bad
# options exit 2 with one line.
#   scripts/paper/test_reproduce.sh [BINARY]
# Exit 77 (ctest: skipped) when Snakemake or Debian's python3 packages are missing.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
binary=$(realpath "${1:-$root/build/bin/swarmbuild}")
py=/usr/bin/python3
if ! "$py" -c "import yaml, pandas, scipy, statsmodels, matplotlib" 2>/dev/null ||
  ! command -v snakemake >/dev/null; then
  echo "SKIP: Snakemake or Debian's python3 packages are missing (scripts/install_deps.sh)"
  exit 77
fi
tmp=$(mktemp -d "${TMPDIR:-/tmp}/test-paper.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
failed=0
bad() { echo "FAILED: $*"; failed=1; }

# Bad options: one line, exit 2, nothing written.
code=0
"$py" "$root/scripts/paper/reproduce.py" --out "$tmp/bad" --runs-scale 0 2>"$tmp/err" || code=$?
[ "$code" = 2 ] && [ "$(wc -l <"$tmp/err")" = 1 ] && grep -q -- "--runs-scale 0" "$tmp/err" ||
  bad "--runs-scale 0: exit $code, $(cat "$tmp/err")"
code=0
"$py" "$root/scripts/paper/reproduce.py" --out "$tmp/bad" --only fig99 2>"$tmp/err" || code=$?
[ "$code" = 2 ] && grep -q -- "--only fig99: expected one of" "$tmp/err" ||
  bad "--only fig99: exit $code, $(cat "$tmp/err")"
[ ! -e "$tmp/bad" ] || bad "a refused call made $tmp/bad"

"$root/scripts/reproduce_paper.sh" --tiny --out "$tmp/paper" --binary "$binary" --jobs 2 \
  >"$tmp/log" 2>&1 || { cat "$tmp/log"; bad "reproduce_paper.sh --tiny exited non-zero"; }
md=$tmp/paper/paper-results.md
if [ -f "$md" ]; then
  for section in "## Fig. 9(b)" "## Fig. 9(c)" "## Fig. 10" "## Fig. 11(a)" "## Fig. 11(b, c)" \
    "## Fig. 12" "## The scaling"; do
    grep -qF "$section" "$md" || bad "no section '$section' in $md"
  done
  verdicts=$(grep -c -E '\*\*(agrees|differs)\*\*' "$md" || true)
  [ "$verdicts" -ge 10 ] || bad "only $verdicts verdicts in $md"
  # The summary at the top lists every claim tested below it, and counts those that agree.
  line=$(grep -E '^[0-9]+ of the [0-9]+ claims tested agree' "$md" || true)
  claims=$(sed -E 's/^[0-9]+ of the ([0-9]+) claims.*/\1/' <<<"$line")
  agreeing=$(sed -E 's/^([0-9]+) of the.*/\1/' <<<"$line")
  summary=$(sed -n '/^## Summary/,/^## Fig/p' "$md")
  rows=$(grep -c -E '^\| .* \| \*\*(agrees|differs)\*\* \|$' <<<"$summary" || true)
  agree_rows=$(grep -c -E '\*\*agrees\*\* \|$' <<<"$summary" || true)
  [ -n "$line" ] && [ "$rows" = "$claims" ] && [ "$agree_rows" = "$agreeing" ] ||
    bad "summary: '$line', $rows rows, $agree_rows agreeing"
  grep -qF "reproduce_paper.sh --tiny" "$md" || bad "$md does not name its command"
  grep -qF "We found no statistical decrease" "$md" || bad "$md does not quote the paper"
  grep -qF "configuration mix" "$md" || bad "$md has no configuration mix"
  # Fig. 12's runs leave the calibrated columns empty: its table has the paper's two intervals
  # and no calibrated row (an empty column once gave "calibrated | 0.0 %").
  grep -qF "| with arrivals (gamma) |" "$md" || bad "$md has no row for the gamma interval"
  ! grep -qF "| calibrated |" "$md" || bad "$md has a calibrated row for runs without it"
  for f in paper-fig12.png paper-scaling.png; do
    [ -s "$tmp/paper/$f" ] || bad "no $f"
  done
  for s in fig9b fig9b-defaults fig9b-tank fig9c fig10 fig11a fig11bc-n02 fig11bc-n04 fig12; do
    [ -f "$tmp/paper/sweeps/$s/runs.csv" ] || bad "no sweep $s"
  done
else
  bad "no $md"
fi
[ "$failed" = 0 ] && echo "ok: reproduce_paper.sh --tiny wrote every claim's section"
exit "$failed"
