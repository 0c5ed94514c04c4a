#!/usr/bin/env bash
# Builds the Blender 4.2+ extension zip of the add-on, with liblightopt
# inside it (lib/liblightopt.so on Linux, the only platform built here):
#
#   scripts/build-extension.sh [OUT.zip]    default: BUILD/lightopt-extension.zip
#
# Install it in Blender 4.2+ with Edit > Preferences > Get Extensions >
# Install from Disk, or `blender --command extension install-file -r user_default ZIP`.
# Environment: LIGHTOPT_BUILD_DIR (default build/), LIGHTOPT_LIBRARY (pack
# this library instead of building one).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${LIGHTOPT_BUILD_DIR:-$root/build}"
if [ -n "${LIGHTOPT_LIBRARY:-}" ]; then
  library="$LIGHTOPT_LIBRARY"
else
  "$root/scripts/build.sh" >/dev/null
  library="$build/native/liblightopt.so"
fi
[ -f "$library" ] || { echo "build-extension: no library at $library" >&2; exit 1; }
/usr/bin/python3 "$root/scripts/build_extension.py" "$root/addon/lightopt" "$library" \
  "${1:-$build/lightopt-extension.zip}"
