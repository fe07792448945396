#!/usr/bin/env bash
# The whole test suite on a fresh machine: installs what is missing, checks the formatting,
# builds with warnings as errors, and runs every test (ctest); runs clang-tidy over our sources
# (scripts/tidy.sh, failing on any finding); then builds again with AddressSanitizer + UBSan and
# runs the suite under them, less the tests labelled `slow` (long statistical tests, which the
# Release pass has run; under the sanitizers they take 40 to 50 s each).
#   scripts/test.sh            everything (what .ci/run does)
#   scripts/test.sh --quick    the Release suite only
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
quick=0
[ "${1:-}" = "--quick" ] && quick=1
"$root/scripts/install_deps.sh"
"$root/scripts/format.sh" --check

echo "== Release build and tests (build/)"
"$root/scripts/build.sh" "$root/build" -DSWARMBUILD_WERROR=ON
(cd "$root/build" && ctest --output-on-failure -j"$(nproc)")

if [ $quick -eq 0 ]; then
  echo "== clang-tidy over our sources (build/compile_commands.json)"
  "$root/scripts/tidy.sh" "$root/build"

  echo "== AddressSanitizer + UBSan build and tests, less the slow ones (build-asan/)"
  cmake -S "$root" -B "$root/build-asan" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DSWARMBUILD_SANITIZE=ON -DSWARMBUILD_WERROR=ON >/dev/null
  cmake --build "$root/build-asan" -j"$(nproc)"
  # LeakSanitizer leaves thread-local storage unscanned (use_tls=0): scanning the TLS of Mesa's
  # drivers crashes its tracer at exit; tests/sanitizers/lsan.supp says why and what that
  # then reports that is not ours.
  (cd "$root/build-asan" && ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 \
    LSAN_OPTIONS="use_tls=0:print_suppressions=0:suppressions=$root/tests/sanitizers/lsan.supp" \
    UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 ctest --output-on-failure -j"$(nproc)" \
    -LE slow)
fi
