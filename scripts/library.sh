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
  name="$(cd "$root/addon/lightopt/core" && /usr/bin/python3 -c \
    'from platforms import library_file_name; print(library_file_name())')"
  library="${LIGHTOPT_BUILD_DIR:-$root/build}/native/$name"
fi
[ -f "$library" ] || { echo "no library at $library" >&2; exit 1; }
echo "$library"
