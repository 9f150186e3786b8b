name: inline
servo_period_s: 0.001
duration_s: 7.0
seed: 3
joint:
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
load: {constant_nm: 0.1, brake_nm: 0.2, steps: [{at_s: 2.0, constant_nm: 0.3, brake_nm: 0.0}]}
drift:
  - {start_s: 1.0, ramp_s: 2.0, coulomb_scale: 1.5, static_scale: 1.5, sigma2_scale: 2.0}
trajectory: {type: sine, amplitude_rad: 0.05, period_s: 6.0}
lanes:
  - name: pd
    compensator:
      type: pd
      feedback:
        lambda_per_s: 5.0          # Λ
        kv_nm_s_rad: 40.0          # kv
        error_rate_filter_hz: 0.0  # first-order low-pass on ė; 0 = plain backward difference
