#!/usr/bin/env bash
# The benchmark study (issue 5): builds lightopt, then regenerates every
# figure in docs/study/ and the study section of docs/RESULTS.md.
#   scripts/study.sh [--quick] [other bench/study.py options]
# A full study takes about 4 minutes on 2 otherwise idle cores (more under
# load); --quick makes fewer, shorter runs.
# Runs already made with the same command and scene are reused: delete
# build/study for a fresh study.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${LIGHTOPT_BUILD_DIR:-$root/build}"
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" -j2 --target lightopt lightopt_cli >/dev/null
exec /usr/bin/python3 "$root/bench/study.py" --build "$build" "$@"
