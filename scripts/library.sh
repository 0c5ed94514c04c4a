#!/usr/bin/env bash
# Prints the liblightopt that scripts/install-addon.sh installs and
# scripts/build-extension.sh packs: $LIGHTOPT_LIBRARY when set, else the one
# scripts/build.sh builds into $LIGHTOPT_BUILD_DIR (default build/; its
# output goes to stderr).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
if [ -n "${LIGHTOPT_LIBRARY:-}" ]; then
  library="$LIGHTOPT_LIBRARY"
else
  "$root/scripts/build.sh" >&2
  library="${LIGHTOPT_BUILD_DIR:-$root/build}/native/liblightopt.so"
fi
[ -f "$library" ] || { echo "no library at $library" >&2; exit 1; }
echo "$library"
