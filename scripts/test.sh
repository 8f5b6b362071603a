#!/usr/bin/env bash
# Set-up (scripts/setup.sh), then the whole test suite through ctest.
# Usage: scripts/test.sh            release build, every test
#        scripts/test.sh --sanitize ASan + UBSan build, the unit tests (core and file parsers)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
if [ "${1:-}" = "--sanitize" ]; then
  build=$("$root/scripts/setup.sh" --sanitize | tail -1)
  export ASAN_OPTIONS=detect_leaks=0:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
  cd "$build" && ctest -L unit -E layering --output-on-failure -j "$(nproc)"
else
  build=$("$root/scripts/setup.sh" | tail -1)
  cd "$build" && ctest --output-on-failure -j "$(nproc)"
fi
