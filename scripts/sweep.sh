#!/usr/bin/env bash
# Runs an experiment file (experiments/*.yaml): every condition and seed a swarmbuild run, on
# Snakemake, locally (--jobs J at a time) or on Slurm (--profile slurm). Resumes: a second call
# runs only what is missing or failed. Results in DIR/{runs.csv,summary.csv,report.md}.
#   scripts/sweep.sh EXPERIMENT.yaml [--out DIR] [--jobs J] [--profile local|slurm|PATH]
#                    [--dry-run] [--binary PATH] [--threads T]
# Builds the program first if build/bin/swarmbuild is missing. On a real cluster, edit the
# `sbatch --parsable` line of scripts/sweep/profiles/slurm/config.yaml (--partition, --account, --qos, --mem, --time,
# --cpus-per-task) or pass a copy with --profile PATH. See docs/experiments.md.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
binary=build/bin/swarmbuild
args=("$@")
for ((i = 0; i < ${#args[@]}; i++)); do
  [ "${args[$i]}" = "--binary" ] && binary=${args[$((i + 1))]:-}
done
if [ "$binary" = build/bin/swarmbuild ] && [ ! -x "$root/build/bin/swarmbuild" ]; then
  "$root/scripts/install_deps.sh"
  "$root/scripts/build.sh" "$root/build"
fi
[ "$binary" = build/bin/swarmbuild ] && args+=(--binary "$root/build/bin/swarmbuild")
# Debian's interpreter has Snakemake, pandas, SciPy, statsmodels and matplotlib (a pyenv
# python3 earlier on PATH may not).
py=/usr/bin/python3
[ -x "$py" ] || py=python3
exec "$py" "$root/scripts/sweep/sweep.py" "${args[@]}"
