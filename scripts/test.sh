#!/usr/bin/env bash
# Sets up everything and runs every test: the native tests (ctest), the
# CLI tests, the add-on tests inside headless Blender 3.4 (Debian's) and on
# the bpy wheels 4.5 and 5.0 (requirements/bpy.txt, installed into the build
# folder by scripts/setup-bpy.sh, also as an extension) and the batch
# pipeline's tests on a local Dask cluster; then the native
# tests again under AddressSanitizer and UndefinedBehaviorSanitizer and a
# short fuzz run of each fuzz target (scripts/test-sanitizers.sh).
#
#   LIGHTOPT_SANITIZERS=off scripts/test.sh    skips the sanitizer build
#   LIGHTOPT_FUZZ_SECONDS=N scripts/test.sh    fuzzes each target N s (default 20)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
"$root/scripts/install-deps.sh"
"$root/scripts/install-pipeline.sh"
"$root/scripts/build.sh"
"$root/scripts/setup-bpy.sh"
(cd "${LIGHTOPT_BUILD_DIR:-$root/build}" && ctest --output-on-failure -j2)
if [ "${LIGHTOPT_SANITIZERS:-on}" != off ]; then
  "$root/scripts/test-sanitizers.sh" "${LIGHTOPT_FUZZ_SECONDS:-20}"
fi
