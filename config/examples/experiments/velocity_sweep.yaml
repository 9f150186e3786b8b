# The example drive's velocity sweep (scripts/make_example_drive_log.sh): the
# shipped sweep, thinned to 3 speeds per decade from 5 mm/s (the slower
# plateaus stick-slip), on drive_joint.yaml at a 10 kHz servo rate.
name: example-drive-velocity-sweep
description: "Velocity sweep 5e-3..1 rad/s, 3 per decade, both directions, 10 kHz."
servo_period_s: 0.0001
duration_s: 35.7585  # the sweep's length (validated: must be >= it)
steady_state_from_s: 0.0
seed: 3
joint: ../drive_joint.yaml
trajectory:
  type: velocity-sweep
  min_speed_rad_s: 5.0e-3
  max_speed_rad_s: 1.0
  speeds_per_decade: 3
  both_directions: true
  settle_distance_rad: 3.0e-3
  min_plateau_s: 1.5
  max_plateau_s: 10.0
  max_acceleration_rad_s2: 2.0
  dwell_s: 0.5
lanes:
  - name: excite
    compensator: ../../compensators/identification_sweep_pd.yaml
