# Model-based compensation on the mismatch joint config/joints/thermal.yaml
# (config/scenarios/mismatch_thermal.yaml): model_lugre.yaml with the fit made on
# that joint, fitted_thermal.yaml in the fit directory (--fit-dir DIR, else
# $STICTION_FIT_DIR, else out/identification). `bash scripts/identify.sh build
# inproc out/identification mismatch` makes it (excite velocity-sweep and
# presliding on the joint, then `stiction fit --model lugre,stribeck`, which
# chooses between the two; it chooses lugre on every mismatch joint). Without
# the fit the suite leaves this lane out. The fit cannot represent this joint's
# friction: its report says so (the comments at the end of the fitted file).
type: model
feedback:
  lambda_per_s: 5.0          # Λ, as the pd lane
  kv_nm_s_rad: 40.0          # kv, as the pd lane
  error_rate_filter_hz: 0.0
inertia_kg_m2: 0.02          # M̂ for the θ̈d feedforward (the joint's data-sheet inertia)
observer: lugre
observer_substeps: 10
fit: fitted_thermal.yaml
