# PD-type baseline of the paper: τ = kv·r, r = ė + Λe, e = θd − θ.
# ė is the backward difference of e over one servo period (position feedback only).
type: pd
feedback:
  lambda_per_s: 5.0          # Λ
  kv_nm_s_rad: 40.0          # kv
  error_rate_filter_hz: 0.0  # first-order low-pass on ė; 0 = plain backward difference
