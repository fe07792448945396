#!/usr/bin/env bash
# The robot controllers side by side: mean completion time with 95 % intervals on the hand,
# 30 and 100 robots, seeds 1-5 (docs/swarm.md's table), in out/controller-study/.
#   scripts/controller_study.sh [flags of scripts/controller_study.py, e.g. --robots 10,30]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/install_deps.sh"
"$root/scripts/build.sh" "$root/build"
cd "$root"
# Debian's interpreter, where python3-scipy is installed (a pyenv python3 may lack it).
py=/usr/bin/python3
[ -x "$py" ] || py=python3
"$py" scripts/controller_study.py --binary build/bin/swarmbuild "$@"
