friction:
  model: lugre
  sigma0_nm_rad: 2000.0
  sigma1_nm_s_rad: 2.0
  sigma2_nm_s_rad: 0.3
  coulomb_nm: 0.85
  static_nm: 1.2
  stribeck_velocity_rad_s: 0.01
fit:
  model: lugre
  residual_rms: 1e-12
