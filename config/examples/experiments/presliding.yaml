# The example drive's presliding run (scripts/make_example_drive_log.sh): open-
# loop torque ramps to ±0.3 N·m and steps of ±0.15 N·m, below the example
# joint's break-away (0.55 N·m), on drive_joint.yaml at a 10 kHz servo rate.
name: example-drive-presliding
description: "Open-loop presliding torque profile below break-away, 10 kHz."
servo_period_s: 0.0001
duration_s: 4.2  # the torque profile's length (validated: must be >= it)
steady_state_from_s: 0.0
seed: 3
joint: ../drive_joint.yaml
trajectory:
  type: sine
  amplitude_rad: 0.0
  period_s: 6.0
lanes:
  - name: excite
    compensator:
      type: torque-profile
      torque_profile:
        peak_torque_nm: 0.3
        ramp_rate_nm_s: 0.5
        step_torque_nm: 0.15
        step_hold_s: 0.3
        rest_s: 0.2
