#!/usr/bin/env bash
# Builds the Blender 4.2+ extension zip of the add-on, with liblightopt
# inside it (lib/liblightopt.so on Linux, the only platform built here):
#
#   scripts/build-extension.sh [OUT.zip]    default: BUILD/lightopt-extension.zip
#
# Install it in Blender 4.2+ with Edit > Preferences > Get Extensions >
# Install from Disk, or `blender --command extension install-file -r user_default ZIP`.
# The zip is then checked by Blender's own validation (`blender_ext.py
# validate`, what `blender --command extension validate` runs) with the newest
# bpy of scripts/setup-bpy.sh; without one (Blender 3.4 has none) it says so.
# Environment: LIGHTOPT_BUILD_DIR (default build/), LIGHTOPT_LIBRARY (pack
# this library instead of building one).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${LIGHTOPT_BUILD_DIR:-$root/build}"
library="$("$root/scripts/library.sh")"
zip="${1:-$build/lightopt-extension.zip}"
/usr/bin/python3 "$root/scripts/build_extension.py" "$root/addon/lightopt" "$library" "$zip"
newest="$(ls -d "$build"/venv-bpy-*/ 2>/dev/null | sort -V | tail -n 1)"
if [ -z "$newest" ]; then
  echo "build-extension: not validated (no bpy environment; run scripts/setup-bpy.sh)"
  [ "${CI:-}" = true ] && exit 1
  exit 0
fi
validator="$("$newest/bin/python" -c "import bpy, os; print(os.path.join(
    bpy.utils.system_resource('SCRIPTS'), 'addons_core', 'bl_pkg', 'cli', 'blender_ext.py'))")"
"$newest/bin/python" "$validator" validate "$zip"
echo "build-extension: $zip passes Blender $(basename "$newest" | sed 's/venv-bpy-//')'s validation"
