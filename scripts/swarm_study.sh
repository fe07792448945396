#!/usr/bin/env bash
# The first results a swarm user wants: completion time against robot count (1 ... 300) and
# failure rate, over seeds, as a table and a plot in out/swarm-study/.
#   scripts/swarm_study.sh [flags of scripts/swarm_study.py, e.g. --shape wall --seeds 5]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/install_deps.sh"
"$root/scripts/build.sh" "$root/build"
cd "$root"
# Debian's interpreter, where python3-matplotlib is installed (a pyenv python3 may lack it).
py=/usr/bin/python3
[ -x "$py" ] || py=python3
"$py" scripts/swarm_study.py --binary build/bin/swarmbuild "$@"
