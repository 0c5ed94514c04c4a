#!/usr/bin/env bash
# The native tests under AddressSanitizer and UndefinedBehaviorSanitizer, and
# a short fuzz run: builds build-asan/ (or $LIGHTOPT_ASAN_BUILD_DIR) with
# clang, -DLIGHTOPT_SANITIZE=address,undefined -DLIGHTOPT_FUZZ=ON, runs every
# ctest test there (native, C ABI and CLI tests, all instrumented), then
# scripts/fuzz.sh for SECONDS_PER_TARGET (default 20) per fuzz target. The
# add-on and study tests are not part of this build (tests/CMakeLists.txt).
#
#   scripts/test-sanitizers.sh [SECONDS_PER_TARGET]
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${LIGHTOPT_ASAN_BUILD_DIR:-$root/build-asan}"
seconds="${1:-20}"

# clang: libFuzzer comes with it.
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ \
  -DLIGHTOPT_SANITIZE=address,undefined -DLIGHTOPT_FUZZ=ON -DLIGHTOPT_BUILD_BENCHMARKS=OFF
cmake --build "$build" -j2
source "$root/tests/sanitizers/environment.sh"
(cd "$build" && ctest --output-on-failure -j2)
"$root/scripts/fuzz.sh" "$build" "$seconds"
