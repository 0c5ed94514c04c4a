#!/usr/bin/env bash
# Installs the lightopt add-on for the current user: builds liblightopt,
# copies the add-on with the library inside it into Blender's user scripts
# (addons/lightopt/) and enables it in the saved preferences, so Blender
# opens with the "lightopt" tab in the 3D View's sidebar (press N).
#
#   scripts/install-addon.sh
#
# Environment: BLENDER (the blender to install into, or a Python with the
# bpy wheel; default: blender on PATH), LIGHTOPT_BUILD_DIR (default build/), LIGHTOPT_LIBRARY (install this
# liblightopt.so instead of building one), and Blender's own
# BLENDER_USER_SCRIPTS / BLENDER_USER_CONFIG to install elsewhere.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
blender="${BLENDER:-blender}"
library="$("$root/scripts/library.sh")"
# Not --factory-startup: the user's preferences are loaded, the add-on is
# enabled in them and they are saved back.
if "$blender" --version 2>&1 | grep -q '^Python'; then  # a Python with the bpy wheel
  env -u LIGHTOPT_LIBRARY "$blender" "$root/scripts/install_addon.py" -- \
    "$root/addon/lightopt" "$library"
else
  # launch.py: Debian's Blender on its own Python, whatever python3 is first on PATH
  env -u LIGHTOPT_LIBRARY /usr/bin/python3 "$root/addon/lightopt/core/launch.py" \
    "$blender" -b --python-exit-code 1 \
    --python "$root/scripts/install_addon.py" -- "$root/addon/lightopt" "$library"
fi
