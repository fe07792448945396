#!/usr/bin/env bash
# clang-tidy with the checks of .clang-tidy over the project's own .cpp files (and, through its
# HeaderFilterRegex, our headers), in parallel, with the compile commands of a build:
#   scripts/tidy.sh [BUILD_DIR]     default build/; it must have been built (the generated LCM
#                                   headers live there)
# Any finding is an error: the script then fails (exit status 1), listing every finding.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
dir=${1:-$root/build}
cd "$root"
if [ ! -f "$dir/compile_commands.json" ]; then
  echo "swarmbuild: $dir/compile_commands.json not found: configure and build first" >&2
  exit 1
fi
# Our sources, not the ones generated in the build tree.
mapfile -t files < <(git ls-files -co --exclude-standard -- '*.cpp' | grep -v '^build')
# Our headers: .clang-tidy's HeaderFilterRegex, anchored here to this checkout, so that nothing
# under the build tree (generated LCM headers) can match.
folders='(agents|apps|bench|maps|planner|tests|world)'
headers="^$(printf '%s' "$root" | sed 's/[].[^$*+?(){}|\\]/\\&/g')/$folders/([a-z_]+/)?[a-z0-9_]+\.hpp\$"
echo "clang-tidy: ${#files[@]} files, $(nproc) at a time"
# Findings go to stdout; stderr's "N warnings generated." counts the third-party code's, which
# are not shown.
if ! printf '%s\n' "${files[@]}" |
    xargs -P"$(nproc)" -n1 clang-tidy -p "$dir" --quiet --warnings-as-errors='*' \
      --header-filter="$headers" \
      2> >(grep -v '^[0-9]* warnings\? generated\.$' >&2); then
  echo "swarmbuild: clang-tidy found problems (above); see .clang-tidy for the checks" >&2
  exit 1
fi
