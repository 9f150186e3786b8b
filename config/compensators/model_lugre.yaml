# Model-based friction compensation with a LuGre model fitted by this project's
# identification pipeline (never the simulator's truth). `fit:` names the file
# in the fit directory: --fit-dir DIR, else $STICTION_FIT_DIR, else
# out/identification under the working directory. scripts/identify.sh makes it
# there, or by hand:
#   stiction excite --experiment all --joint config/joints/nominal.yaml --out out/identification
#   stiction fit --data out/identification/velocity_sweep.csv \
#                --data out/identification/presliding.csv \
#                --model lugre --out out/identification/fitted_lugre.yaml
# (`friction_file: PATH` instead names a file relative to this one.)
# Control law τ = kv·r + M̂·θ̈d + F̂, r = ė + Λe. F̂ is the LuGre observer of
# Canudas de Wit et al.: the bristle estimate ẑ driven by the desired velocity
# θ̇d (dẑ/dt = θ̇d − σ0|θ̇d|ẑ/g(θ̇d), backward Euler, observer_substeps per
# servo period), F̂ = σ0ẑ + σ1 dẑ/dt + σ2θ̇d. θ̇d rather than an estimated
# velocity: the only velocity signal is the backward difference of a quantised
# encoder, which the stiff bristle dynamics would turn into torque noise.
type: model
feedback:
  lambda_per_s: 5.0          # Λ, as the pd lane
  kv_nm_s_rad: 40.0          # kv, as the pd lane
  error_rate_filter_hz: 0.0
inertia_kg_m2: 0.02          # M̂ for the θ̈d feedforward (the fit's inertia_kg_m2 agrees)
observer: lugre              # lugre | static
observer_substeps: 10        # (default 10)
fit: fitted_lugre.yaml       # in the fit directory
