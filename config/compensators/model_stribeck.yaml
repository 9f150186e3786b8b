# Model-based compensation with a static Stribeck model fitted to the velocity
# sweep (see model_lugre.yaml for the pipeline; fit with --model stribeck):
# τ = kv·r + M̂·θ̈d + F̂, F̂ = g(θ̇d)·sgn(θ̇d) + σ2·θ̇d (feedforward on θ̇d).
type: model
feedback:
  lambda_per_s: 5.0
  kv_nm_s_rad: 40.0
  error_rate_filter_hz: 0.0
inertia_kg_m2: 0.02
observer: static
fit: fitted_stribeck.yaml  # in the fit directory
