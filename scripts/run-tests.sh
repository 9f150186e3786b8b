#!/usr/bin/env bash
# The whole test suite on a fresh Debian 12 machine: install what is missing,
# build, and run every ctest test (unit and integration), two at a time; then
# the sanitizer/fuzzing stages named in STICTION_SANITIZERS (default "fuzz":
# the libFuzzer targets, 60 s each; "asan tsan fuzz" runs all of
# scripts/run-sanitizers.sh, "" none — see README "Sanitizers and fuzzing").
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
ctest --test-dir build --output-on-failure --parallel 2 --timeout 600
read -r -a sanitizer_stages <<<"${STICTION_SANITIZERS-fuzz}"
if [ ${#sanitizer_stages[@]} -gt 0 ]; then
  bash scripts/run-sanitizers.sh "${sanitizer_stages[@]}"
fi
