#!/usr/bin/env bash
# Installs the bpy wheels pinned in requirements/bpy.txt, one virtual
# environment each: BUILD/venv-bpy-<major>.<minor> (BUILD: $LIGHTOPT_BUILD_DIR,
# default build/), made from Debian's /usr/bin/python3. An environment that
# already holds its pinned version is left alone. scripts/test.sh runs this
# before the tests; the tests never download anything.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${LIGHTOPT_BUILD_DIR:-$root/build}"
requirements="$root/requirements/bpy.txt"
python=/usr/bin/python3
mkdir -p "$build"
mapfile -t wheels < <(grep -E '^bpy==' "$requirements")
mapfile -t extras < <(grep -vE '^(bpy==|#|$)' "$requirements")
for pin in "${wheels[@]}"; do
  version="${pin#bpy==}"
  venv="$build/venv-bpy-${version%.*}"
  if [ -x "$venv/bin/python" ] && "$venv/bin/python" - "$pin" "${extras[@]}" <<'PY'
import sys
from importlib import metadata
for pin in sys.argv[1:]:
    name, _, version = pin.partition("==")
    try:
        if metadata.version(name) != version:
            sys.exit(1)
    except metadata.PackageNotFoundError:
        sys.exit(1)
PY
  then
    echo "setup-bpy: $venv has $pin"
    continue
  fi
  echo "setup-bpy: installing $pin into $venv"
  rm -rf "$venv"
  "$python" -m venv "$venv"
  "$venv/bin/python" -m pip install -q "$pin" "${extras[@]}"
done
echo "setup-bpy: every environment of $requirements is installed"
