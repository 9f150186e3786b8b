# Identification experiment 2 of 3 (stiction excite --experiment presliding):
# open-loop torque ramps and steps below break-away (θd ≡ 0); exposes σ0 and σ1.
name: identification-presliding
description: "Open-loop presliding torque profile for sigma0 and sigma1."
servo_period_s: 0.001
duration_s: 6.6  # the torque profile's length (validated: must be >= it)
steady_state_from_s: 0.0
seed: 1
joint: ../../joints/nominal.yaml
trajectory:
  type: sine
  amplitude_rad: 0.0
  period_s: 6.0
lanes:
  - name: excite
    compensator: ../../compensators/identification_presliding.yaml
