# A mismatch joint (issue 18): the nominal joint (nominal.yaml) whose friction
# falls as the joint warms up, heated by its own friction power. The fitted
# models (LuGre, Stribeck) have constant parameters, so a fit sees a mixture of
# the cold and the warm joint (unmodelled_friction.h, FrictionThermalParams):
#   τ_th dΔT/dt = R_th·F·v − ΔT
#   Fc, Fs × exp(−α_c ΔT),  σ2 × exp(−α_v ΔT)
# At 1 rad/s (1.15 W) the joint would settle about 15 K above ambient (less:
# warming lowers the power), with a 4 min time constant: the identification
# sweep (193 s) warms it by several K, the paper's sine (≈ 0.03 W) hardly.
# α_v = 0.03/K: gear oil's viscosity halves in about 25 K; α_c = 0.004/K.
# Units are SI and rotational: rad, rad/s, N·m, kg·m², K, W.
inertia_kg_m2: 0.02
torque_limit_nm: 10.0
integration_substeps: 10
friction:
  model: lugre
  sigma0_nm_rad: 2000.0
  sigma1_nm_s_rad: 2.0
  sigma2_nm_s_rad: 0.3       # σ2 at ambient
  coulomb_nm: 0.85           # Fc at ambient
  static_nm: 1.2             # Fs at ambient
  stribeck_velocity_rad_s: 0.01
  thermal:
    thermal_resistance_k_w: 15.0  # R_th: steady rise per watt of friction power
    time_constant_s: 240.0        # τ_th = R_th·C_th
    coulomb_per_k: 0.004          # α_c
    viscous_per_k: 0.03           # α_v
