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
# A failed test gets one more run (--repeat until-pass:2): on 2 shared cores the real-time
# and kill -9 tests can lose to the scheduler, and Fast DDS 2.9.1 can abort a process whose
# SIGKILLed peer died holding a shared-memory lock (seen once in ~15 kills; see README
# "Faults"). A test that fails twice fails the run.
ctest --test-dir build --output-on-failure --parallel 2 --timeout 600 --repeat until-pass:2
read -r -a sanitizer_stages <<<"${STICTION_SANITIZERS-asan tsan fuzz}"
if [ ${#sanitizer_stages[@]} -gt 0 ]; then
  bash scripts/run-sanitizers.sh "${sanitizer_stages[@]}"
fi
