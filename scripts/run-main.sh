#!/usr/bin/env bash
# The main job on a fresh Debian 12 machine: install what is missing, build,
# identify the joint's friction (excitation runs over DDS, Ceres fits), and compare the
# PD, model-based and SRWNN compensators on the paper's scenario.
# Output in out/identification/ and out/paper/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
# excite over DDS (recorder + joint + controller; the fit reads what crossed the
# wire) → fit: out/identification/fitted_lugre.yaml, fitted_stribeck.yaml
bash scripts/identify.sh build dds-lockstep
build/bin/stiction compare --scenario config/scenarios/paper.yaml --out out/paper
