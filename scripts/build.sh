#!/usr/bin/env bash
# Configures and builds stiction into build/ (Release, the `default` preset of
# CMakePresets.json: `cmake --preset default && cmake --build --preset default`
# is the same by hand). Extra arguments go to the CMake configure step.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake --preset default "$@"
cmake --build --preset default --parallel "$(nproc)"
