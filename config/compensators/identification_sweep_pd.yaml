# The velocity sweep's loop (identification only): a stiff position loop,
# kv·Λ = 2000 N·m/rad instead of the paper's 200, so the steady lag F/(kv·Λ)
# builds in seconds, not minutes, at 1e-4 rad/s, with a low rate gain kv = 5:
# the encoder's quantisation reaches the torque as kv·ė, and a noisy torque
# dithers the LuGre bristles (with kv = 40 the mean torque at 1e-3 rad/s is
# 60 % low).
type: pd
feedback:
  lambda_per_s: 400.0
  kv_nm_s_rad: 5.0
  error_rate_filter_hz: 0.0
