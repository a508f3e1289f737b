#!/usr/bin/env bash
# Sets up (tools/setup.sh), then runs the whole test suite: the fast unit
# tests and the statistical tests (CTest labels "unit" and "stat"), then the
# unit tests again under AddressSanitizer + UndefinedBehaviorSanitizer.
#
#   tools/test.sh            everything (what CI runs)
#   tools/test.sh -L unit    only the fast tests of the release build
set -euo pipefail
cd "$(dirname "$0")/.."
tools/setup.sh release
if [ $# -gt 0 ]; then
    exec ctest --test-dir build/release --output-on-failure "$@"
fi
ctest --test-dir build/release --output-on-failure -j 2
tools/setup.sh asan
ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
    ctest --test-dir build/asan --output-on-failure -j 2 -L unit
