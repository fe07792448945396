#!/usr/bin/env bash
# Tests of scripts/sweep.sh, with the real program and Snakemake:
#   files:    bad experiment files (unknown key, bad value, unknown command, ...) exit 2 with
#             one line naming the file and the key, and nothing runs; --dry-run runs nothing.
#   workflow: a tiny sweep killed half way and resumed (only the missing runs rerun; the killed
#             one is redone whole: its files equal a fresh run's); the file changed (new
#             conditions run, old runs kept); a run whose replay check fails is marked failed
#             with the reason, and a second call runs it again; unfinished runs summarised as
#             survival (Kaplan-Meier), and a `require` not met.
#   tiny:     experiments/ci-tiny.yaml (two conditions, two seeds): every output there.
#   scripts/test_sweep.sh [files|tiny|workflow|all] [BINARY]   (ctest: sweep_files, sweep_tiny,
#                                                               sweep_workflow)
# Exit 77 (ctest: skipped) when Snakemake or Debian's python3 packages are missing.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
part=${1:-all}
binary=$(realpath "${2:-$root/build/bin/swarmbuild}")
sweep=("$root/scripts/sweep.sh")
py=/usr/bin/python3
[ -x "$binary" ] || { echo "test_sweep: no program at $binary (build first)" >&2; exit 2; }
if ! "$py" -c "import yaml, pandas, scipy, statsmodels, matplotlib" 2>/dev/null; then
  echo "SKIP: Debian's python3-yaml, -pandas, -scipy, -statsmodels or -matplotlib is missing" \
    "(scripts/install_deps.sh installs them)"
  exit 77
fi
tmp=$(mktemp -d "${TMPDIR:-/tmp}/test-sweep.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
passed=0
failed=0
ok() { echo "ok: $*"; passed=$((passed + 1)); }
bad() { echo "FAILED: $*"; failed=$((failed + 1)); }
check() { # check DESCRIPTION COMMAND...: passes when the command succeeds
  local what=$1
  shift
  if "$@"; then ok "$what"; else bad "$what"; fi
}

# expect_refused NAME YAML EXPECTED-STDERR: exit 2, that one line, no directory made.
expect_refused() {
  local name=$1 yaml=$2 expected=$3 code=0
  printf '%s\n' "$yaml" >"$tmp/$name.yaml"
  "${sweep[@]}" "$tmp/$name.yaml" --out "$tmp/out-$name" --binary "$binary" \
    >"$tmp/$name.out" 2>"$tmp/$name.err" || code=$?
  local err
  err=$(cat "$tmp/$name.err")
  if [ "$code" -eq 2 ] && [ "$err" = "$expected" ] && [ ! -e "$tmp/out-$name" ]; then
    ok "$name: exit 2, one line, nothing run"
  else
    bad "$name: exit $code, stderr: $err (expected: $expected)"
  fi
}

files() {
  expect_refused unknown-key 'name: t
command: swarm
seeds: 2
fixed: {shape: wall, robotz: 3}' \
    "sweep: error: $tmp/unknown-key.yaml: fixed.robotz: unknown flag of \`swarmbuild swarm\` (did you mean robots?): expected one of $("$binary" flags swarm --json | "$py" -c '
import json, sys
owned = {"out", "seed", "quiet", "force", "validate-only", "threads", "help"}
print(", ".join(sorted(f["name"] for f in json.load(sys.stdin)["flags"] if f["name"] not in owned)))')"
  expect_refused bad-value 'name: t
command: swarm
seeds: 2
fixed: {shape: wall}
grid: {robots: [3, 0]}' \
    "sweep: error: $tmp/bad-value.yaml: grid.robots: --robots 0: expected 1 to 100000 (in the condition robots=0)"
  expect_refused bad-choice 'name: t
command: async
seeds: [1, 7]
grid: {site-safety: [joint, sometimes]}' \
    "sweep: error: $tmp/bad-choice.yaml: grid.site-safety: $("$binary" async --site-safety sometimes --validate-only 2>&1 | sed 's/^swarmbuild: error: //') (in the condition site-safety=sometimes)"
  expect_refused bad-map 'name: t
command: assemble
seeds: 1
fixed: {shape: no-such-shape}' \
    "sweep: error: $tmp/bad-map.yaml: fixed.shape: $("$binary" assemble --shape no-such-shape --validate-only 2>&1 | sed 's/^swarmbuild: error: //')"
  expect_refused unknown-command 'name: t
command: swarn
seeds: 2' \
    "sweep: error: $tmp/unknown-command.yaml: command: unknown command 'swarn': expected one of $("$binary" flags swarn 2>&1 | sed 's/.*expected one of //')"
  expect_refused owned-key 'name: t
command: swarm
seeds: 2
fixed: {seed: 4}' \
    "sweep: error: $tmp/owned-key.yaml: fixed.seed: set by the sweep, not the file: seeds come from the \`seeds\` key"
  expect_refused top-key 'name: t
command: swarm
seed: 2' \
    "sweep: error: $tmp/top-key.yaml: seed: unknown key: expected one of name, command, seeds, fixed, grid, results, require"
  expect_refused bad-seeds 'name: t
command: swarm
seeds: 0' \
    "sweep: error: $tmp/bad-seeds.yaml: seeds: 0: expected a count >= 1 (seeds 1..N) or a list of whole numbers >= 0"
  expect_refused bad-yaml 'name: [t' \
    "sweep: error: $tmp/bad-yaml.yaml: line 2: not valid YAML: expected ',' or ']', but got '<stream end>'"

  # --dry-run: the runs listed, none run.
  "${sweep[@]}" "$root/experiments/ci-tiny.yaml" --out "$tmp/dry" --binary "$binary" --dry-run \
    >"$tmp/dry.out"
  check "--dry-run lists the 4 runs" [ "$(grep -c '^would run ' "$tmp/dry.out")" -eq 4 ]
  check "--dry-run runs nothing" [ ! -e "$tmp/dry/runs" ]

  # A folder another sweep is using: exit 2, one line naming the folder, no plan written there;
  # once the other has ended, the same call runs.
  mkdir -p "$tmp/busy"
  flock -o "$tmp/busy/sweep.lock" sleep 60 & # -o: the lock is flock's own, not sleep's
  local holder=$! code=0 i
  for ((i = 0; i < 100; i++)); do
    flock -n "$tmp/busy/sweep.lock" true || break
    sleep 0.05
  done
  "${sweep[@]}" "$root/experiments/ci-tiny.yaml" --out "$tmp/busy" --binary "$binary" \
    --dry-run >"$tmp/busy.out" 2>"$tmp/busy.err" || code=$?
  pkill -P "$holder" sleep 2>/dev/null || true # flock then ends, and lets the lock go
  wait "$holder" 2>/dev/null || true
  local expected="sweep: error: $tmp/busy: another sweep is using this folder (another process); wait for it to end, or give another --out"
  if [ "$code" -eq 2 ] && [ ! -e "$tmp/busy/plan.json" ] && [ "$(cat "$tmp/busy.err")" = "$expected" ]; then
    ok "a folder another sweep is using: exit 2, one line naming it, no plan written"
  else
    bad "a folder another sweep is using: exit $code, stderr: $(cat "$tmp/busy.err")"
  fi
  code=0
  "${sweep[@]}" "$root/experiments/ci-tiny.yaml" --out "$tmp/busy" --binary "$binary" \
    --dry-run >"$tmp/busy.out" 2>&1 || code=$?
  check "the same folder once the other sweep has ended: runs" [ "$code" -eq 0 ]

  # The time left: each run left as long as the finished runs of its condition (a: 1 s, b: 10 s;
  # c, none finished: their mean, 5.5 s), at this call's pace (22 s of wall for 11 s of runs):
  # (3 x 1 + 1 x 10 + 1 x 5.5) x 2 = 37 s, where one mean per run would say 55 s.
  check "the time left weighs each run left by its condition" [ "$("$py" - "$root" "$tmp/eta" <<'PY'
import json, sys, time
from pathlib import Path
sys.path.insert(0, sys.argv[1] + "/scripts/sweep")
import sweep
out = Path(sys.argv[2])
ids = [f"{c}/seed-{s}" for c, n in (("a", 4), ("b", 2), ("c", 1)) for s in range(1, n + 1)]
progress = sweep.Progress(out, ids)
for run, wall in (("a/seed-1", 1.0), ("b/seed-1", 10.0)):
    (out / "runs" / run).parent.mkdir(parents=True, exist_ok=True)
    (out / "runs" / f"{run}.status.json").write_text(
        json.dumps({"status": "ok", "wall_seconds": wall}))
progress.start_time = time.time() - 22
print(progress.line()[1])
PY
)" = "sweep: 2 done, 0 failed, 5 left of 7; time left: about 37 s" ]
}

tiny() {
  command -v snakemake >/dev/null || {
    echo "SKIP: snakemake is not installed (scripts/install_deps.sh installs it)"
    exit 77
  }
  local out=$tmp/tiny
  "${sweep[@]}" "$root/experiments/ci-tiny.yaml" --out "$out" --binary "$binary" --jobs 2 \
    >"$tmp/tiny.out" 2>&1 || bad "tiny: exit $?: $(tail -5 "$tmp/tiny.out")"
  check "tiny: runs.csv: 4 runs, all ok, with the keys, the seed and the results" \
    [ "$("$py" -c "
import pandas; r = pandas.read_csv('$out/runs.csv')
print(len(r), sorted(set(r.status)), sorted(set(r.robots)), sorted(set(r.seed)), set(r['shape']),
      r.experiment[0], bool((r.total_time > 0).all()), bool(r.complete.all()))")" \
      = "4 ['ok'] [3, 10] [1, 2] {'wall'} ci-tiny True True" ]
  check "tiny: summary.csv: 2 conditions, n, mean, sd and interval around the mean" \
    [ "$("$py" -c "
import pandas; s = pandas.read_csv('$out/summary.csv')
ok = (s.total_time_ci_low <= s.total_time_mean) & (s.total_time_mean <= s.total_time_ci_high)
print(len(s), list(s.n), bool(ok.all()), bool((s.total_time_sd > 0).all()))")" = "2 [2, 2] True True" ]
  check "tiny: report.md and the plots" [ -s "$out/report.md" ] && [ -s "$out/total_time.png" ]
  check "tiny: every run has a manifest with an end" [ "$("$py" -c "
import json, glob
print(sorted({json.load(open(m))['end'] is not None for m in glob.glob('$out/runs/*/seed-*/manifest.json')}))")" = "[True]" ]
}

status_field() { "$py" -c "import json,sys; print(json.load(open(sys.argv[1]))[sys.argv[2]])" "$@"; }

workflow() {
  command -v snakemake >/dev/null || {
    echo "SKIP: snakemake is not installed (scripts/install_deps.sh installs it)"
    exit 77
  }
  local out=$tmp/wf yaml=$tmp/wf.yaml
  cat >"$yaml" <<'EOF'
name: wf
command: swarm
seeds: 2
fixed: {shape: arch}
grid: {robots: [10]}
EOF
  # 1. Killed half way: the whole sweep (Snakemake, the job, swarmbuild) once a run has
  # started (its manifest is there) and before it has finished (no status).
  setsid "${sweep[@]}" "$yaml" --out "$out" --binary "$binary" --jobs 1 >"$tmp/kill.out" 2>&1 &
  local pid=$! killed="" i
  for ((i = 0; i < 1200; i++)); do
    for m in "$out"/runs/*/seed-*/manifest.json; do
      [ -f "$m" ] || continue
      local run=${m%/manifest.json}
      # Half way: swarmbuild still running (no end in its manifest), another run finished.
      if [ ! -f "$run.status.json" ] && grep -q '"end": null' "$m" &&
        ls "$out"/runs/*/seed-*.status.json >/dev/null 2>&1; then
        killed=$run
        break
      fi
    done
    [ -n "$killed" ] && break
    sleep 0.05
  done
  kill -KILL -- -"$pid" 2>/dev/null || true
  wait "$pid" 2>/dev/null || true
  if [ -z "$killed" ]; then
    bad "kill: no run caught half way"
    return
  fi
  local first
  first=$(ls "$out"/runs/*/seed-*.status.json)
  check "kill: the killed run has no status" [ ! -f "$killed.status.json" ]
  # (The program may, rarely, have finished in the milliseconds between the look and the kill;
  # the run is still unfinished for the sweep, as it has no status.)
  if [ "$(status_field "$killed/manifest.json" end)" = None ]; then
    ok "kill: its manifest has no end (swarmbuild was killed while running)"
  else
    echo "note: swarmbuild had just finished when the sweep was killed; its checks had not"
  fi
  local first_mtime
  first_mtime=$(stat -c %Y.%y "$first")
  sleep 1
  # 2. Resumed: only the killed run runs again, whole.
  "${sweep[@]}" "$yaml" --out "$out" --binary "$binary" --jobs 1 >"$tmp/resume.out" 2>&1 ||
    bad "resume: exit $?"
  check "resume: 1 run to run" grep -q "2 runs of \`swarmbuild swarm\`; 1 to run" "$tmp/resume.out"
  check "resume: the finished run was kept" [ "$(stat -c %Y.%y "$first")" = "$first_mtime" ]
  check "resume: the killed run is done" [ "$(status_field "$killed.status.json" status)" = ok ]
  check "resume: its manifest has an end" [ "$(status_field "$killed/manifest.json" end)" != None ]
  local seed=${killed##*seed-}
  "$binary" swarm --shape arch --robots 10 --seed "$seed" --threads 1 --quiet \
    --out "$tmp/fresh" >/dev/null
  check "resume: the redone run equals a fresh one (events.lcm)" \
    cmp -s "$killed/events.lcm" "$tmp/fresh/events.lcm"
  check "resume: the redone run equals a fresh one (placements.csv)" \
    cmp -s "$killed/placements.csv" "$tmp/fresh/placements.csv"
  check "resume: runs.csv has 2 ok rows" [ "$("$py" -c "
import pandas; r = pandas.read_csv('$out/runs.csv'); print((r.status == 'ok').sum())")" = 2 ]
  check "resume: progress was shown" grep -q "2 done, 0 failed, 0 left of 2; time left: 0 s" \
    "$tmp/resume.out"

  # 3. The file changed: a new robot count; the old runs are kept.
  local before
  before=$(stat -c %Y.%y "$out"/runs/*/seed-*.status.json | sort | tr '\n' ' ')
  sed -i 's/robots: \[10\]/robots: [10, 20]/' "$yaml"
  "${sweep[@]}" "$yaml" --out "$out" --binary "$binary" --jobs 2 >"$tmp/change.out" 2>&1 ||
    bad "change: exit $?"
  check "change: 2 new runs to run" grep -q "4 runs of \`swarmbuild swarm\`; 2 to run" \
    "$tmp/change.out"
  local after_old
  after_old=$(for f in "$out"/runs/robots-10-*/seed-*.status.json; do stat -c %Y.%y "$f"; done |
    sort | tr '\n' ' ')
  check "change: the old runs' files are untouched" [ "$before" = "$after_old" ]
  check "change: summary.csv has 2 conditions, each n=2 and complete" [ "$("$py" -c "
import pandas; s = pandas.read_csv('$out/summary.csv')
print(len(s), list(s.n), list(s.completion_rate))")" = "2 [2, 2] [1.0, 1.0]" ]

  # 4. A run whose replay check fails (its log cut short after it was written, by a wrapper
  # around the real program) is marked failed with the reason; the sweep exits 1.
  cat >"$tmp/damaging-swarmbuild" <<EOF
#!/usr/bin/env bash
# The real program; then, for a run with seed 2, the last 3 bytes of its log cut off.
"$binary" "\$@"
code=\$?
out=""; seed=""
while [ \$# -gt 0 ]; do
  case \$1 in --out) out=\$2 ;; --seed) seed=\$2 ;; esac
  shift
done
if [ -n "\$out" ] && [ "\$seed" = 2 ] && [ -f "\$out/events.lcm" ]; then
  truncate -s -3 "\$out/events.lcm"
fi
exit \$code
EOF
  chmod +x "$tmp/damaging-swarmbuild"
  cat >"$tmp/fail.yaml" <<'EOF'
name: fail
command: swarm
seeds: 2
fixed: {shape: wall, robots: 3}
EOF
  local code=0
  "${sweep[@]}" "$tmp/fail.yaml" --out "$tmp/fail" --binary "$tmp/damaging-swarmbuild" \
    >"$tmp/fail.out" 2>&1 || code=$?
  check "failed check: the sweep exits 1" [ "$code" -eq 1 ]
  local failed_status
  failed_status=$(ls "$tmp"/fail/runs/*/seed-2.status.json)
  check "failed check: seed 2 is failed" [ "$(status_field "$failed_status" status)" = failed ]
  check "failed check: the reason names the replay check" \
    grep -q '"reason": "replay --check failed' "$failed_status"
  check "failed check: seed 1 is ok" \
    [ "$(status_field "${failed_status%seed-2.status.json}seed-1.status.json" status)" = ok ]
  check "failed check: runs.csv says failed, with the reason" [ "$("$py" -c "
import pandas; r = pandas.read_csv('$tmp/fail/runs.csv').set_index('seed')
print(r.status[1], r.status[2], str(r.reason[2]).startswith('replay --check failed'))")" = "ok failed True" ]
  check "failed check: report.md lists it" grep -q "## Failed runs" "$tmp/fail/report.md"
  check "failed check: summary.csv counts it" [ "$("$py" -c "
import pandas; s = pandas.read_csv('$tmp/fail/summary.csv'); print(s.n[0], s.n_ok[0], s.n_failed[0])")" = "2 1 1" ]
  # Again with the real program: only the failed run runs, and passes.
  "${sweep[@]}" "$tmp/fail.yaml" --out "$tmp/fail" --binary "$binary" >"$tmp/refail.out" 2>&1 ||
    bad "failed check: second call exit $?"
  check "failed check: the second call runs only the failed run" \
    grep -q "2 runs of \`swarmbuild swarm\`; 1 to run (1 failed before)" "$tmp/refail.out"
  check "failed check: now ok" [ "$(status_field "$failed_status" status)" = ok ]

  # 5. Unfinished runs (the `nearest` controller): with a time limit of 420 s, seeds 2 and 5
  # complete the wall (398.196623 and 407.686523 s) and seed 1 does not (31 of 32 cubes). Kaplan-Meier, seed 1 censored at
  # 420 s: the fraction not complete is 2/3 after 398.2 s and 1/3 after 407.7 s, so the median
  # (statsmodels: the first time it is below 1/2) is 407.686523. The mean is left empty, and the
  # file's requirement (complete) is unmet by seed 1: exit 1.
  cat >"$tmp/km.yaml" <<'EOF'
name: km
command: swarm
seeds: [1, 2, 5]
fixed: {shape: wall, robots: 3, max-time: 420, controller: nearest}
require: {complete: true}
EOF
  code=0
  "${sweep[@]}" "$tmp/km.yaml" --out "$tmp/km" --binary "$binary" --jobs 2 >"$tmp/km.out" 2>&1 ||
    code=$?
  check "survival: a requirement not met exits 1" [ "$code" -eq 1 ]
  check "survival: the unmet requirement is named" \
    grep -q "REQUIREMENT NOT MET by .*/seed-1: complete = False (required: True)" "$tmp/km.out"
  check "survival: Kaplan-Meier median, no mean, completion rate 2/3" [ "$("$py" -c "
import pandas; s = pandas.read_csv('$tmp/km/summary.csv').iloc[0]
print(s.survival, s.total_time_km_median, pandas.isna(s.total_time_mean),
      round(s.completion_rate, 4), s.n_ok)")" = "True 407.686523 True 0.6667 3" ]
  check "survival: the curve" [ "$("$py" -c "
import pandas; c = pandas.read_csv('$tmp/km/survival.csv')
print(list(c.time), [round(p, 4) for p in c.not_complete])")" = \
    "[398.196623, 407.686523] [0.6667, 0.3333]" ]
  check "survival: report.md says so" grep -q "## Unfinished runs: survival" "$tmp/km/report.md"
  check "survival: report.md lists the unmet requirement" \
    grep -q "## Requirements not met" "$tmp/km/report.md"
}

case $part in
  files) files ;;
  tiny) tiny ;;
  workflow) workflow ;;
  all) files && tiny && workflow ;;
  *) echo "usage: scripts/test_sweep.sh [files|tiny|workflow|all] [BINARY]" >&2; exit 2 ;;
esac
echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
