#!/usr/bin/env bash
# Identification on the nominal joint: the excitation experiments
# (config/scenarios/identification/), then the Ceres fits the model-based
# lanes read (config/compensators/model_*.yaml):
#   out/identification/fitted_lugre.yaml, fitted_stribeck.yaml
# and two more LuGre fits beside them that no lane reads: the whole-trajectory
# fit (σ0, σ1, M, Fs from the 30 s PD run instead of the presliding run) and
# the refined fit (all seven parameters from presliding + trajectory, started
# from the sweep):
#   out/identification/fitted_lugre_trajectory.yaml, fitted_lugre_refined.yaml
# Usage: scripts/identify.sh [BUILD_DIR] [TRANSPORT] [OUT_DIR] [FITS]
#   TRANSPORT inproc (default; the test fixture) or dds-lockstep (the main job:
#   the data are what the recorder saw on the wire, byte-identical to inproc).
#   OUT_DIR the fit directory to write (default out/identification; the tests
#   use BUILD_DIR/test-fits and pass it to the commands as STICTION_FIT_DIR).
#   FITS all (default) or lanes: only the two fits the lanes read (the test
#   fixture; the trajectory and refined fits take 20 s in a release build but
#   minutes under ASan or TSan, and test `identify_all_fits` runs them); or
#   mismatch: only the fits of the mismatch joints' model lanes
#   (config/compensators/model_<joint>.yaml): for each of asymmetric, ripple,
#   gms, thermal, the sweep and presliding experiments on config/joints/<joint>.yaml
#   into OUT_DIR/<joint>/, then `fit --model lugre,stribeck` (the fit chooses,
#   and its report says whether the model explains the data) into
#   OUT_DIR/fitted_<joint>.yaml. gms is fitted with M given (0.02 kg·m², the
#   joint's data sheet): with M free the fit drives M to 0 and refuses itself;
#   or arm: only the fits of the 6-joint arm's model lanes
#   (config/compensators/model_arm_jk.yaml, config/scenarios/arm.yaml): for
#   each of arm_j1 … arm_j6, the sweep and presliding experiments on
#   config/joints/arm_jk.yaml into OUT_DIR/arm_jk/, then `fit --model lugre`
#   into OUT_DIR/fitted_arm_jk.yaml. `excite` sizes the sweep's loop for the
#   joint's inertia (kv ∝ M); the presliding peak is capped (--max-torque-nm)
#   at 0.35·φ1, 70 % of the joint's published sliding friction φ1/2 (Gaz et al.
#   2019, the arm's data sheet here: arm.yaml), as the nominal experiment's
#   0.6 N·m is 71 % of its Fc, so that it stays below break-away.
set -euo pipefail
cd "$(dirname "$0")/.."
bin="${1:-build}/bin/stiction"
transport="${2:-inproc}"
out="${3:-out/identification}"
fits="${4:-all}"
case "$fits" in all | lanes | mismatch | arm) ;; *) echo "identify.sh: FITS must be all, lanes, mismatch or arm, not '$fits'" >&2; exit 2 ;; esac
# The nominal joint integrates in 10 sub-steps per period (config/joints/nominal.yaml):
# its records are fitted with that very discretisation, so the model lanes get
# the parameters of the plant they run against (the fit's default estimates
# the continuous-time parameters of a real joint; on this simulator's records
# that is sigma1 +8 %, and a noise-free trajectory's prediction error does not
# tolerate the mismatch: see README, "Identification: excite → fit").
same=(--substeps 10 --no-extrapolation)
if [ "$fits" = mismatch ]; then
  for joint in asymmetric ripple gms thermal; do
    given=()
    [ "$joint" = gms ] && given=(--inertia-kg-m2 0.02)
    for experiment in velocity-sweep presliding; do
      "$bin" --log-level warn excite --experiment "$experiment" --joint "config/joints/$joint.yaml" \
        --transport "$transport" --domain $(( $$ % 200 )) --out "$out/$joint"
    done
    "$bin" --log-level warn fit --data "$out/$joint/velocity_sweep.csv" --data "$out/$joint/presliding.csv" \
      --model lugre,stribeck "${same[@]}" "${given[@]}" --out "$out/fitted_$joint.yaml"
  done
  exit 0
fi
if [ "$fits" = arm ]; then
  # φ1 [N·m] of axes A1–A6 (Gaz et al. 2019, as quoted in config/scenarios/arm.yaml).
  phi1=(0.54615 0.87224 0.64068 1.2794 0.83904 0.30301)
  for k in 1 2 3 4 5 6; do
    joint="arm_j$k"
    peak=$(awk -v p="${phi1[$((k - 1))]}" 'BEGIN { printf "%.2g", 0.35 * p }')
    for experiment in velocity-sweep presliding; do
      cap=()
      [ "$experiment" = presliding ] && cap=(--max-torque-nm "$peak")
      "$bin" --log-level warn excite --experiment "$experiment" --joint "config/joints/$joint.yaml" \
        "${cap[@]}" --transport "$transport" --domain $(( $$ % 200 )) --out "$out/$joint"
    done
    "$bin" --log-level warn fit --data "$out/$joint/velocity_sweep.csv" --data "$out/$joint/presliding.csv" \
      --model lugre "${same[@]}" --out "$out/fitted_$joint.yaml"
  done
  exit 0
fi
# Over DDS: a domain id of our own (pid-based, 0..199) so parallel runs do not meet.
"$bin" --log-level warn excite --experiment all --transport "$transport" \
  --domain $(( $$ % 200 )) --out "$out"
"$bin" --log-level warn fit --data "$out/velocity_sweep.csv" --data "$out/presliding.csv" \
  --model lugre "${same[@]}" --out "$out/fitted_lugre.yaml"
"$bin" --log-level warn fit --data "$out/velocity_sweep.csv" \
  --model stribeck --out "$out/fitted_stribeck.yaml"
[ "$fits" = lanes ] && exit 0
"$bin" --log-level warn fit --data "$out/velocity_sweep.csv" --data "$out/trajectory.csv" \
  --model lugre "${same[@]}" --out "$out/fitted_lugre_trajectory.yaml"
"$bin" --log-level warn fit --data "$out/velocity_sweep.csv" --data "$out/presliding.csv" \
  --data "$out/trajectory.csv" --refine-static --model lugre "${same[@]}" --out "$out/fitted_lugre_refined.yaml"
