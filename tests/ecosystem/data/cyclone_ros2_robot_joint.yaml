# The joint that tests/ecosystem/cyclone_ros2_robot.c simulates (both of its
# joints), as a stiction joint file: the in-process reference of
# Ros2Emulator.* (stiction's own plant on the same equations and values).
# Keep the values equal to kPlant in that file: Ros2Emulator.RobotSimulatesThe
# JointOfItsStictionFile compares them with what `cyclone_ros2_robot
# --print-plant` prints.
#   M θ̈ = sat(τ) − F,  F = σ0 z + σ1 ż + σ2 θ̇,  ż = θ̇ − σ0|θ̇| z / g(θ̇),
#   g(v) = Fc + (Fs − Fc) exp(−(v/vs)²)
# The emulator integrates with RK4 in 40 sub-steps of its 2 ms period;
# stiction's plant with its implicit sub-step, here 20 per 2 ms (0.1 ms, as
# the nominal joint's 10 per 1 ms).
inertia_kg_m2: 0.02
viscous_nm_s_rad: 0.0
stiffness_nm_rad: 0.0
gravity_nm: 0.0
torque_limit_nm: 10.0
integration_substeps: 20
friction:
  model: lugre
  sigma0_nm_rad: 2000.0
  sigma1_nm_s_rad: 2.0
  sigma2_nm_s_rad: 0.3
  coulomb_nm: 0.85
  static_nm: 1.2
  stribeck_velocity_rad_s: 0.01
encoder:
  counts_per_rev: 0          # the emulator's default --counts-per-rev 0: exact θ
  noise_std_rad: 0.0
