#!/usr/bin/env bash
# pytest on a bpy wheel's virtual environment (scripts/setup-bpy.sh makes them):
#
#   tests/addon/run_bpy_pytest.sh VENV TEST_FILE [EXTENSION_ZIP]
#
# Blender's user folders are a fresh temporary one, so no user's add-ons or
# extensions take part. With EXTENSION_ZIP the add-on under test is that zip,
# installed by Blender's extension machinery (tests/addon/blender/conftest.py)
# and loading the library inside it (LIGHTOPT_LIBRARY is unset for that).
# A missing environment fails under CI=true; elsewhere the test is skipped
# (exit 77) with the command that installs it.
set -euo pipefail
venv="$1" test_file="$2" zip="${3:-}"
if [ ! -x "$venv/bin/python" ]; then
  echo "no bpy environment at $venv: run scripts/setup-bpy.sh"
  [ "${CI:-}" = true ] && exit 1
  exit 77
fi
user="$(mktemp -d)"
trap 'rm -rf "$user"' EXIT
export BLENDER_USER_RESOURCES="$user"
if [ -n "$zip" ]; then
  export LIGHTOPT_TEST_EXTENSION="$zip"
  unset LIGHTOPT_LIBRARY
fi
"$venv/bin/python" -m pytest -q -p no:cacheprovider "$test_file"
