#!/usr/bin/env bash
# The main job, end to end, as a new user runs it from a fresh clone:
# installs what is missing (Debian packages), builds, builds the small-office
# scene (thesis 5.1.1) in headless Blender, optimises it with ADAM Dynamic in
# background Blender and writes, under out/demo/ (or $LIGHTOPT_DEMO_OUT):
#   small_office.blend      the scene, dark, with its light targets
#   small_office.glb        the same scene for the lightopt CLI
#   small_office_lit.blend  the lit scene: lamps, candidate arrows
#   report.json, log.csv    the run's report and its log of every evaluation
#   small_office_lit.png    a Cycles render of the result, with the arrows
#                           of the last candidate search if it found any
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
out="${LIGHTOPT_DEMO_OUT:-$root/out/demo}"
blender="${BLENDER:-blender}"
# Debian's Blender takes its Python from the first python3 on PATH: start it
# without a virtual environment's or pyenv's (addon/lightopt/core/launch.py).
launch=(/usr/bin/python3 "$root/addon/lightopt/core/launch.py")

"$root/scripts/install-deps.sh"
"$root/scripts/build.sh"
export LIGHTOPT_LIBRARY="${LIGHTOPT_BUILD_DIR:-$root/build}/native/liblightopt.so"
mkdir -p "$out"

echo "demo: building the small office"
"${launch[@]}" "$blender" -b --factory-startup --python-exit-code 1 \
  --python "$root/blender_scenes/small_office.py" -- \
  --blend "$out/small_office.blend" --glb "$out/small_office.glb" 2>&1 | grep '^small_office:'

echo "demo: optimising it with ADAM Dynamic and rendering the result"
"${launch[@]}" "$blender" -b --factory-startup "$out/small_office.blend" --python-exit-code 1 \
  --python "$root/addon/lightopt/batch.py" -- \
  --method dynamic --seed 1 \
  --out "$out/small_office_lit.blend" --report "$out/report.json" --log "$out/log.csv" \
  --render "$out/small_office_lit.png" --samples 16 --resolution 640 360 2>&1 \
  | grep '^lightopt-batch:'

echo "demo: done; results in $out"
