# Fs = 0.5 N·m below Fc = 0.85 N·m: LuGre needs static_nm >= coulomb_nm.
inertia_kg_m2: 0.02
torque_limit_nm: 10.0
friction:
  model: lugre
  sigma0_nm_rad: 2000.0
  sigma1_nm_s_rad: 2.0
  sigma2_nm_s_rad: 0.3
  coulomb_nm: 0.85
  static_nm: 0.5
  stribeck_velocity_rad_s: 0.01
