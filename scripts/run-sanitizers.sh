#!/usr/bin/env bash
# The sanitizer and fuzzing stages (README "Sanitizers and fuzzing"), each
# timed:
#   asan: ASan+UBSan build (CMake preset `asan`, build-asan/), every unit and
#         integration test;
#   tsan: TSan build (preset `tsan`, build-tsan/), the DDS node tests
#         (label integration: tests/nodes, tests/dds and the DDS suite entry);
#   fuzz: the libFuzzer targets (preset `fuzz`, clang 14, build-fuzz/), each for
#         FUZZ_SECONDS (default 60) from a copy of its seed corpus.
# Usage: scripts/run-sanitizers.sh [asan] [tsan] [fuzz]   (default: all three)
# Exits non-zero if any stage fails; a sanitizer report fails its test.
set -euo pipefail
cd "$(dirname "$0")/.."
stages=("$@")
[ ${#stages[@]} -eq 0 ] && stages=(asan tsan fuzz)
status=0
summary=()

timed() {  # NAME COMMAND...: runs COMMAND, records its wall time and result
  local name=$1 start rc
  shift
  start=$(date +%s)
  echo "== run-sanitizers: $name"
  if "$@"; then rc=0; else rc=$?; status=1; fi
  summary+=("$name: $([ $rc -eq 0 ] && echo ok || echo "FAILED ($rc)") in $(( $(date +%s) - start )) s")
}

for stage in "${stages[@]}"; do
  case "$stage" in
    asan)
      timed "asan build" bash -c 'cmake --preset asan >/dev/null && cmake --build --preset asan'
      timed "asan ctest (unit + integration)" ctest --preset asan
      ;;
    tsan)
      timed "tsan build" bash -c 'cmake --preset tsan >/dev/null && cmake --build --preset tsan'
      timed "tsan ctest (DDS node tests)" ctest --preset tsan
      ;;
    fuzz)
      timed "fuzz build + run" bash scripts/fuzz.sh "${FUZZ_SECONDS:-60}"
      ;;
    *)
      echo "run-sanitizers: unknown stage '$stage' (asan, tsan, fuzz)" >&2
      exit 2
      ;;
  esac
done
printf 'run-sanitizers: %s\n' "${summary[@]}"
exit $status
