# The nominal low-speed joint of DESIGN.md: a direct-drive joint with dynamic
# (LuGre) friction. Units are SI and rotational: rad, rad/s, N·m, kg·m².
# M θ̈ + C θ̇ + K(θ) + F(θ̇, z) + τ_load = sat(τ)
inertia_kg_m2: 0.02          # M
viscous_nm_s_rad: 0.0        # C, viscous/coupling term outside friction (default 0)
stiffness_nm_rad: 0.0        # K(θ) = stiffness·θ + gravity·sin θ (default 0)
gravity_nm: 0.0              # (default 0)
torque_limit_nm: 10.0        # the drive saturates here
integration_substeps: 10     # implicit plant sub-steps per servo period (default 10)
friction:
  model: lugre               # lugre | stribeck | coulomb-viscous
  sigma0_nm_rad: 2000.0      # σ0 bristle stiffness
  sigma1_nm_s_rad: 2.0       # σ1 bristle damping
  sigma2_nm_s_rad: 0.3       # σ2 viscous friction
  coulomb_nm: 0.85           # Fc
  static_nm: 1.2             # Fs (break-away), must be >= Fc
  stribeck_velocity_rad_s: 0.01  # vs
encoder:
  counts_per_rev: 0          # 0: ideal position measurement (default 0)
  noise_std_rad: 0.0         # additive Gaussian noise σ (default 0)
