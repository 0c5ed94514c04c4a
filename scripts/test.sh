#!/usr/bin/env bash
# Sets up everything and runs every test: the native tests (ctest), the
# CLI tests and the add-on tests inside headless Blender.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
"$root/scripts/install-deps.sh"
"$root/scripts/build.sh"
cd "${LIGHTOPT_BUILD_DIR:-$root/build}"
ctest --output-on-failure -j2
