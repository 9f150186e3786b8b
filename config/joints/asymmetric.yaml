# A mismatch joint (issue 18): the nominal joint (nominal.yaml) with friction
# that differs between the two directions of motion, as a gear with a preload
# or a lip seal whose lip leans one way does. The fitted models (LuGre,
# Stribeck) have one g(v) for both directions, so they cannot represent it.
#   g(v) = Fc± + (Fs± − Fc±)·exp(−(v/vs±)²),  ± = sgn(v),  in LuGre's
#   ż = v − σ0|v|z/g(v), F = σ0 z + σ1 ż + σ2 v  (Canudas de Wit et al. 1995)
# Units are SI and rotational: rad, rad/s, N·m, kg·m².
inertia_kg_m2: 0.02
torque_limit_nm: 10.0
integration_substeps: 10
friction:
  model: lugre
  sigma0_nm_rad: 2000.0
  sigma1_nm_s_rad: 2.0
  sigma2_nm_s_rad: 0.3
  coulomb_nm: 0.85           # Fc+ (positive velocity): the nominal joint's
  static_nm: 1.2             # Fs+
  stribeck_velocity_rad_s: 0.01  # vs+
  negative_direction:        # g(v) for v < 0 (the rest is shared)
    coulomb_nm: 0.68         # Fc− = 0.8 Fc+
    static_nm: 0.90          # Fs− = 0.75 Fs+
    stribeck_velocity_rad_s: 0.015  # vs− = 1.5 vs+
