#!/usr/bin/env bash
# Runs every fuzz target of a LIGHTOPT_FUZZ=ON build for a fixed time each,
# from its seed corpus (written by the build) and the corpus earlier runs grew
# (BUILD/fuzz-corpus/TARGET). Prints one line of figures per target; a crash
# leaves its input in BUILD/fuzz-artifacts/ and fails the script.
#
#   scripts/fuzz.sh [BUILD_DIR] [SECONDS_PER_TARGET]     defaults: build-asan, 20
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="$(cd "${1:-$root/build-asan}" && pwd)"
seconds="${2:-20}"
source "$root/tests/sanitizers/environment.sh"

status=0
for fuzzer in "$build"/tests/fuzz/fuzz_*; do
  [ -x "$fuzzer" ] || continue
  target="${fuzzer##*/fuzz_}"
  corpus="$build/fuzz-corpus/$target"
  artifacts="$build/fuzz-artifacts/$target-"
  mkdir -p "$corpus" "$(dirname "$artifacts")"
  log="$build/fuzz-$target.log"
  # -timeout: an input that takes 10 s is a hang; -rss_limit_mb: one that
  # needs 2 GB is a memory bomb. Both count as failures. -max_len: inputs up
  # to 256 KB (deep nesting, many primitives need room); a dictionary of the
  # format's keys and magic numbers where tests/fuzz has one.
  dictionary=()
  [ -f "$root/tests/fuzz/$target.dict" ] && dictionary=(-dict="$root/tests/fuzz/$target.dict")
  if ! "$fuzzer" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
      -max_len=262144 "${dictionary[@]}" \
      -artifact_prefix="$artifacts" "$corpus" "$build/tests/fuzz/seeds/$target" >"$log" 2>&1; then
    echo "fuzz $target: FAILED, see $log and ${artifacts}*" >&2
    tail -n 40 "$log" >&2
    status=1
    continue
  fi
  stat() { sed -n "s/^stat::$1: *//p" "$log" | tail -n 1; }
  echo "fuzz $target: $(stat number_of_executed_units) executions in ${seconds} s" \
       "($(stat average_exec_per_sec) exec/s), corpus $(ls "$corpus" | wc -l) files" \
       "(+$(stat new_units_added)), peak RSS $(stat peak_rss_mb) MB, no crash"
done
exit $status
