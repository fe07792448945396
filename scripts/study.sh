#!/usr/bin/env bash
# Runs one of the study scripts (scripts/NAME.py) on a fresh machine: installs what is missing,
# builds the program, then runs the script with Debian's interpreter, where python3-matplotlib
# and python3-scipy are installed (a pyenv python3 may lack them).
#   scripts/study.sh NAME [flags of scripts/NAME.py]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
name=${1:?usage: scripts/study.sh NAME [flags], NAME one of controller_study, failure_study, fluidic_study, heuristics_study, scaling_study}
shift
[ -f "$root/scripts/$name.py" ] || { echo "scripts/study.sh: no scripts/$name.py" >&2; exit 2; }
"$root/scripts/install_deps.sh"
"$root/scripts/build.sh" "$root/build"
cd "$root"
py=/usr/bin/python3
[ -x "$py" ] || py=python3
"$py" "scripts/$name.py" --binary build/bin/swarmbuild "$@"
