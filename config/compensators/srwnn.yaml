# The SRWNN compensator with inputs that scale themselves: the default srwnn
# lane. The paper's network (srwnn_paper.yaml: read that file first for how its
# layer sizes and m, d, θ were read), with two changes:
#   1. input_scaling: running-peak instead of the paper trajectory's fixed peaks,
#   2. λ = 3000 instead of 1300 (as srwnn_tuned.yaml).
#
# Why the inputs must scale themselves. Each wavelet node sees x_i = v_i / s_i.
# With the fixed s_i of srwnn_paper.yaml (the peaks of θd = 0.05 sin(2πt/6)),
# a trajectory 10× larger or 3× faster puts x_i near 10 and z = x_i/d near 2,
# where ψ(z) ≈ −0.4 or less; the product Φ_j of five such values is ≈ 0, the
# regressor of the weight law vanishes (‖Ŵ‖ stayed near 1e-6 at A = 0.5 rad)
# and the lane falls back to PD (0.8–1.2× in four of the nine speed-sweep cells).
#
# Which inputs: all five of the paper, v = [e, ė, θd, θ̇d, θ̈d], each with its own
# scale. How the scales adapt: a peak detector with slow decay, per input,
#   s_i(k) = max(floor_i, |v_i(k)|, s_i(k−1)·exp(−Ts/T_mem)),  s_i = floor_i at start,
# so s_i follows a larger motion in the same cycle and a smaller one within a
# few T_mem. Not the reference's planned range: the compensator sees one
# setpoint per cycle (over DDS it may come from another node), e and ė have no
# range known ahead at all, and on a periodic reference the running peak is the
# reference's range after one period anyway.
#
# Why they stay bounded: by construction |x_i| ≤ 1 on every cycle, and
#   floor_i ≤ s_i(k) ≤ max(floor_i, largest |v_i| seen so far),
# so no scale reaches zero or grows past the signals. Why the weight law stays
# well posed: the regressor is Φ_j = Π_i ψ((x_i + θφ − m)/d) with m = 0, θ = 0,
# d = 5 and |x_i| ≤ 1, so 0.74 ≈ ψ(0.2)^5 ≤ Φ_j ≤ 1 on any trajectory: the
# adaptation gain λ·ΣΦ_j² lies in [1.1λ, 2λ] whatever the amplitude or speed
# (the fixed scale lets it collapse to 0), the weights stay under the
# projection bound, and s_i moves only as fast as the signal does (up) or by
# the factor exp(−Ts/T_mem) per cycle (down), so Φ never jumps. A larger scale
# (after a big move, or from encoder noise on ė) only moves x toward the
# wavelets' centre, the safe direction. The scales are compensator state,
# reset with it, and a pure function of the inputs seen: a lane computes the
# same in process and over DDS.
#
# The values. floor: far below the signals of any motion worth compensating
# (e: 1e-6 rad, 100× below the errors this lane reaches); they matter only
# before the signals rise above them, and for a signal that stays at zero. T_mem = 20 s, the slowest period of the speed sweep:
# measured, 2 s / 20 s / 60 s give the same table within 11 % (the worst cell
# 13.3× / 14.3× / 14.3×), and λ = 1300 with this scaling gives 6.7–34×: the
# adaptation gain bound of srwnn_paper.yaml's comment holds here too, so λ is
# raised as in srwnn_tuned.yaml. Flatter wavelets measure better still
# (d = 20: worst cell 18.6×; the network is then an adaptive bias, the d → ∞
# limit of srwnn_paper.yaml's comment); d = 5 is kept so that this file differs
# from srwnn_tuned.yaml in the scaling only.
#
# Measured on the nominal joint, the nine speed-sweep cells (T = 2, 6, 20 s ×
# A = 0.005, 0.05, 0.5 rad; `stiction compare --suite`, entry speed-sweep):
# 14.3× to 79× better peak error than PD, peak torque at most 1.33× PD's
# (tests/core/closed_loop_test.cc, ClosedLoop.SelfScalingSrwnnBeatsPdTenfoldAcrossSpeedSweep).
type: srwnn
feedback:
  lambda_per_s: 5.0          # Λ
  kv_nm_s_rad: 40.0          # kv
  error_rate_filter_hz: 0.0  # ė: plain backward difference of e
network:
  inputs: [e, e_dot, theta_d, theta_d_dot, theta_d_ddot]
  input_scaling: running-peak  # fixed (input_scale) | running-peak (these two keys)
  # Smallest scale of each input [rad, rad/s, rad, rad/s, rad/s²].
  input_scale_floor: [1.0e-6, 1.0e-4, 1.0e-4, 1.0e-4, 1.0e-3]
  input_scale_memory_s: 20.0   # T_mem [s]: decay time of the held peak
  product_nodes: 2
  # One row per input, one column per product node (as srwnn_paper.yaml).
  translation: [[0, 0], [0, 0], [0, 0], [0, 0], [0, 0]]
  dilation: [[5, 5], [5, 5], [5, 5], [5, 5], [5, 5]]
  self_feedback: [[0, 0], [0, 0], [0, 0], [0, 0], [0, 0]]
  linear_terms: false        # no direct input→output terms (they destabilise the loop)
adaptation:
  learning_rate: 3000        # λ (paper: 1300)
  initial_weight: 0.0        # weights start at zero
  projection: true           # keep ‖Ŵ‖ ≤ weight_norm_bound (bounded whatever r does)
  weight_norm_bound: 20.0    # [N·m]; 10× the largest friction swing
  adapt_wavelets: false      # adapting m, d, θ is an extension, off here
robust:
  gain_nm: 0.0               # off, as in srwnn_paper.yaml (why: see there)
  boundary_layer_rad_s: 0.0
