#!/usr/bin/env bash
# The whole test suite on a fresh Debian 12 machine: install what is missing,
# build, and run every ctest test (unit and integration), two at a time; then
# the sanitizer/fuzzing stages named in STICTION_SANITIZERS (default
# "asan tsan fuzz": the ASan+UBSan build with every unit and integration test,
# the TSan build with the DDS node tests, the libFuzzer targets 60 s each; a
# subset such as "fuzz" runs only those, "" none — see README "Sanitizers and
# fuzzing").
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
# Every test must pass on its first run: no --repeat. A timing-bound test takes its bound
# from a measurement of this machine (see its comment); the real-time recovery tests run
# alone (RUN_SERIAL) because each real-time lane takes most of a core. The stall matrix
# (RecoveryStall.*, Recovery.JointStoppedBySignalFor100ms) and
# Recovery.JointKilledAndRestartedMidRun are back in since session 9: they had failed
# one clean run in two (lanes oscillating at the torque limit after bursts of late
# commands); the cause was a loop with no delay margin (kv*Ts/M = 2), and the lane
# controller's delay-degraded mode fixed it (README "Recovery"): 3 runs of the matrix in
# a row passed with it on a host busy with two builds, one with every lane in every case.
# The output is kept in build/ctest.log; if a test fails, what its assertions
# said is repeated at the end (the end of a long log is what a reader sees).
ctest_status=0
ctest --test-dir build --output-on-failure --parallel 2 --timeout 600 2>&1 |
  tee build/ctest.log || ctest_status=$?
# Real-time tests skip themselves when the host's own timer cannot keep a 1 ms
# period (tests/support/realtime_host.h; ctest does not print a skipped test's
# output, `ctest --test-dir build -R NAME -V` shows its figure). List them.
if grep -q '\*\*\*Skipped' build/ctest.log; then
  echo "== run-tests: SKIPPED tests (real-time ones: this host could not keep a 1 ms period when they ran;"
  echo "   LoadQosProfiles.UnreadableFileIsNamed: running as root, every file is readable):"
  grep -E '\*\*\*Skipped' build/ctest.log | sed -E 's/^ *[0-9]+\/[0-9]+ Test +#[0-9]+: ([^ ]+) .*/   \1/' || true
fi
if [ "$ctest_status" -ne 0 ]; then
  echo "== run-tests: ctest failed ($ctest_status); the failed assertions (all in build/ctest.log):"
  grep -E -A4 '^[^ ]+:[0-9]+: Failure$|^unknown file: Failure' build/ctest.log | head -150 || true
  grep -E '^\[ measured \]' build/ctest.log | tail -40 || true
  grep -E -A30 '^The following tests FAILED' build/ctest.log || true
  exit "$ctest_status"
fi
read -r -a sanitizer_stages <<<"${STICTION_SANITIZERS-asan tsan fuzz}"
if [ ${#sanitizer_stages[@]} -gt 0 ]; then
  bash scripts/run-sanitizers.sh "${sanitizer_stages[@]}"
fi
