# Identification experiment 1 of 3 (stiction excite --experiment velocity-sweep):
# closed-loop constant-velocity plateaus at log-spaced speeds, 1e-4 to 1 rad/s,
# 6 per decade, each forward then backward, from rest, with a dwell at rest in
# between. The fit takes the mean applied torque over the settled half of each
# plateau: the steady-state (Stribeck) friction map.
# To identify another joint, copy this directory and change `joint:` (or pass
# `stiction excite --joint FILE`).
name: identification-velocity-sweep
description: "Velocity sweep 1e-4..1 rad/s, both directions, for the static friction fit."
servo_period_s: 0.001
duration_s: 193.07  # the sweep's length (validated: must be >= it)
steady_state_from_s: 0.0
seed: 1
joint: ../../joints/nominal.yaml
trajectory:
  type: velocity-sweep
  min_speed_rad_s: 1.0e-4
  max_speed_rad_s: 1.0
  speeds_per_decade: 6
  both_directions: true
  settle_distance_rad: 3.0e-3    # plateau ≥ this travel at low speed
  min_plateau_s: 1.5
  max_plateau_s: 10.0
  max_acceleration_rad_s2: 2.0
  dwell_s: 0.5
lanes:
  - name: excite
    compensator: ../../compensators/identification_sweep_pd.yaml
