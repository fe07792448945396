# shellcheck shell=bash
# Sourced by the benchmark scripts: sets `root` (the checkout) and `bin` (build/bin/swarmbuild),
# building the program first if it is not there.
#   source "$(dirname "$0")/lib/swarmbuild_binary.sh"
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
bin="$root/build/bin/swarmbuild"
[ -x "$bin" ] || "$root/scripts/build.sh" "$root/build" >/dev/null
