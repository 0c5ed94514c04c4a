#!/usr/bin/env bash
# Makes the batch pipeline's virtual environment, build/venv-pipeline (or
# $LIGHTOPT_BUILD_DIR/venv-pipeline), from Debian's python3 with the versions
# pinned in requirements/pipeline.txt, and puts pipeline/ on its path.
# Skips the install when pip freeze already shows exactly those versions.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
venv="${LIGHTOPT_BUILD_DIR:-$root/build}/venv-pipeline"
requirements="$root/requirements/pipeline.txt"

pinned() { grep -v '^#' "$requirements" | sed '/^$/d' | sort -f; }
if [ -x "$venv/bin/python" ] &&
   [ "$("$venv/bin/python" -m pip freeze --exclude-editable 2>/dev/null | sort -f)" = "$(pinned)" ]; then
  echo "install-pipeline: $venv has the pinned versions"
else
  /usr/bin/python3 -m venv "$venv"
  "$venv/bin/python" -m pip install --disable-pip-version-check --quiet -r "$requirements"
fi
site="$("$venv/bin/python" -c 'import sysconfig; print(sysconfig.get_path("purelib"))')"
echo "$root/pipeline" > "$site/lightopt_pipeline.pth"
