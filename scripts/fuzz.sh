#!/usr/bin/env bash
# Runs each libFuzzer target for a bounded time from a copy of its seed corpus
# (tests/fuzz/corpus/<target>/ is never modified). Builds the `fuzz` preset
# first unless --no-build. Prints one summary line per target (executions,
# final corpus size) and exits non-zero on any crash, leak or timeout.
# Usage: scripts/fuzz.sh [--no-build] [SECONDS_PER_TARGET]   (default 60)
set -euo pipefail
cd "$(dirname "$0")/.."
build=1
if [ "${1:-}" = "--no-build" ]; then build=0; shift; fi
seconds="${1:-60}"
targets=(fuzz_config_yaml fuzz_lane_csv fuzz_joint_command)

if [ "$build" = 1 ]; then
  cmake --preset fuzz >/dev/null
  cmake --build --preset fuzz
fi

work=$(mktemp -d "${TMPDIR:-/tmp}/stiction-fuzz.XXXXXX")
trap 'rm -rf "$work"' EXIT
export ASAN_OPTIONS="detect_leaks=1:halt_on_error=1"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
status=0
for t in "${targets[@]}"; do
  mkdir -p "$work/$t/corpus" "$work/$t/artifacts"
  cp tests/fuzz/corpus/$t/* "$work/$t/corpus/"
  log="$work/$t/log.txt"
  start=$(date +%s)
  if build-fuzz/bin/$t -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
       -print_final_stats=1 -artifact_prefix="$work/$t/artifacts/" "$work/$t/corpus" \
       >"$log" 2>&1; then
    result=ok
  else
    result=FAILED
    status=1
  fi
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)
  corpus=$(ls "$work/$t/corpus" | wc -l)
  echo "fuzz: $t: $result, ${execs:-?} executions in $(( $(date +%s) - start )) s (${rate:-?}/s), corpus $(ls tests/fuzz/corpus/$t | wc -l) -> $corpus inputs"
  if [ "$result" = FAILED ]; then
    tail -40 "$log"
    mkdir -p out/fuzz-artifacts
    cp -r "$work/$t/artifacts/." out/fuzz-artifacts/ 2>/dev/null || true
    echo "fuzz: $t: crashing inputs copied to out/fuzz-artifacts/"
  fi
done
exit $status
