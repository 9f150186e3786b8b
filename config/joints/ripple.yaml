# A mismatch joint (issue 18): the nominal joint (nominal.yaml) driven through
# a gear stage whose meshing modulates friction with position. The fitted
# models (LuGre, Stribeck) have no θ in them, so they cannot represent it.
#   Fc(θ) = ρ(θ)·Fc, Fs(θ) = ρ(θ)·Fs, ρ(θ) = 1 + Σ_k a_k cos(k·n·θ + φ_k)
# (unmodelled_friction.h: friction ripple of the mesh's varying normal load, as
# Armstrong-Hélouvry, Dupont, Canudas de Wit 1994 report on geared joints; not
# cogging, which is an additive torque at rest as well).
# n = 50 mesh periods per joint revolution: one period is 2π/50 = 0.126 rad,
# so the paper's ±0.05 rad sine crosses most of one. ±20 % peak ripple.
# Units are SI and rotational: rad, rad/s, N·m, kg·m².
inertia_kg_m2: 0.02
torque_limit_nm: 10.0
integration_substeps: 10
friction:
  model: lugre
  sigma0_nm_rad: 2000.0
  sigma1_nm_s_rad: 2.0
  sigma2_nm_s_rad: 0.3
  coulomb_nm: 0.85           # Fc at ρ = 1
  static_nm: 1.2             # Fs at ρ = 1
  stribeck_velocity_rad_s: 0.01
  ripple:
    mesh_order: 50           # n: tooth engagements per joint revolution
    harmonics:               # a_k cos(k·n·θ + φ_k)
      - {order: 1, amplitude: 0.15, phase_rad: 0.0}
      - {order: 2, amplitude: 0.05, phase_rad: 0.7}
encoder:
  counts_per_rev: 0
  # A real encoder's noise (about that of 2^20 counts per revolution). The
  # fit's sweep takes a plateau as steadily sliding when its position deviates
  # from a line by at most 3× the reading noise: with a noise-free encoder
  # every ripple plateau fails that test and the fit stops ("0 steadily
  # sliding plateaus"); with 2e-5 rad the lanes' derivative action turns the
  # noise into 12 N·m torque peaks, past the limit.
  noise_std_rad: 3.0e-6
