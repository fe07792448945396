#!/usr/bin/env bash
# The paper's section 6 reproduced: runs experiments/paper/*.yaml through scripts/sweep.sh and
# writes docs/paper-results.md (claims, our figures with 95 % intervals, tests, plots).
#   scripts/reproduce_paper.sh [--out DIR] [--doc FILE] [--runs-scale F] [--jobs J]
#                              [--only fig9b,fig9c,fig10,fig11a,fig11bc,fig12,scaling] [--tiny]
# The default is the paper's run counts (150, 50, 120 per condition); --runs-scale shrinks them.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
if [ ! -x "$root/build/bin/swarmbuild" ]; then
  "$root/scripts/install_deps.sh"
  "$root/scripts/build.sh" "$root/build"
fi
py=/usr/bin/python3
[ -x "$py" ] || py=python3
exec "$py" "$root/scripts/paper/reproduce.py" "$@"
