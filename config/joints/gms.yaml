# A mismatch joint (issue 18): the nominal joint's sliding friction
# (nominal.yaml: Fc, Fs, vs, σ2) with Generalized Maxwell-Slip presliding
# (Al-Bender, Lampaert, Swevers 2005): four spring–slider elements instead of
# LuGre's one bristle state, so presliding hysteresis has non-local memory
# (unmodelled_friction.h, MaxwellSlipParams):
#   F = Σ F_i + σ2 v; stick dF_i/dt = k_i v (until |F_i| = α_i s(v)),
#   slip dF_i/dt = sgn(v) C (α_i − F_i/s(v)) (until v reverses),
#   s(v) = Fc + (Fs − Fc) exp(−(v/vs)²)
# Σ k_i = 2000 N·m/rad is the nominal σ0 (the same initial presliding
# stiffness); element i slips at δ_i = α_i Fs / k_i = 0.12, 0.48, 1.2, 2.4 mrad
# (LuGre's one bristle: Fs/σ0 = 0.6 mrad). Element damping 2.0 is the nominal σ1.
# Units are SI and rotational: rad, rad/s, N·m, kg·m².
inertia_kg_m2: 0.02
torque_limit_nm: 10.0
integration_substeps: 10
friction:
  model: gms                 # lugre | stribeck | coulomb-viscous | gms (joint files only)
  sigma2_nm_s_rad: 0.3       # σ2
  coulomb_nm: 0.85           # Fc
  static_nm: 1.2             # Fs
  stribeck_velocity_rad_s: 0.01  # vs
  elements:                  # k_i, α_i (Σ α_i = 1)
    - {stiffness_nm_rad: 1000.0, weight: 0.1}
    - {stiffness_nm_rad: 500.0, weight: 0.2}
    - {stiffness_nm_rad: 300.0, weight: 0.3}
    - {stiffness_nm_rad: 200.0, weight: 0.4}
  element_damping_nm_s_rad: 2.0  # Σ d_i, shared in proportion to k_i
  slip_attraction_nm_s: 20.0     # C: a slipping element follows α_i s(v) within s/C ≈ 50 ms
