#!/usr/bin/env bash
# Site-safety studies: the price of joint safety under the paper's sequential model, and a
# stress run of the asynchronous protocol (up to 1,000 robots, high delay and loss, many
# seeds; fails if any run reaches a dead state). Tables in out/site-safety/.
#   scripts/site_safety.sh [price|stress|all] [extra flags of scripts/site_safety_study.py]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
study=${1:-all}
shift || true
"$root/scripts/install_deps.sh"
"$root/scripts/build.sh" "$root/build"
cd "$root"
python3 scripts/site_safety_study.py "$study" --binary build/bin/swarmbuild "$@"
