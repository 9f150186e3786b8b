# The joint behind the example drive logs (drive_sweep.csv, drive_presliding.csv):
# deliberately unlike the nominal joint (heavier, stiffer bristles, lower and
# wider Stribeck dip, a 2^20 counts/rev encoder with noise). It is the truth
# the README's "Identify your own drive" fit is compared with; the fit itself
# never reads this file. Units SI: rad, rad/s, N·m, kg·m².
inertia_kg_m2: 0.05
viscous_nm_s_rad: 0.0
stiffness_nm_rad: 0.0
gravity_nm: 0.0
torque_limit_nm: 5.0
integration_substeps: 10     # at the 10 kHz servo of the experiments: 1 MHz, close to continuous
friction:
  model: lugre
  sigma0_nm_rad: 8000.0
  sigma1_nm_s_rad: 4.0
  sigma2_nm_s_rad: 0.12
  coulomb_nm: 0.35
  static_nm: 0.55
  stribeck_velocity_rad_s: 0.02
encoder:
  counts_per_rev: 1048576
  noise_std_rad: 1.0e-6
