# config/compensators/srwnn.yaml (read it for the network and the input
# scaling) for a 500 Hz loop, the rate of cyclone_ros2_robot: srwnn.yaml's
# feedback (the paper's Λ = 5, kv = 40) is past the discrete stability edge
# at 2 ms (in process at 2 ms on the robot's joint: 5.4e-2 rad peak error,
# the torque at the limit), so the feedback is pd_robust.yaml's (Λ = 20,
# kv = 10) and λ = 1000 (measured in process at 2 ms, θd = 0.05 sin(2πt/6),
# t >= 6 s of 12 s: λ = 300: 1.1e-3 rad, 1000: 3.7e-4 rad, 3000: unstable,
# 7.6e-3 rad; pd_robust alone 5.3e-3 rad).
type: srwnn
feedback:
  lambda_per_s: 20.0         # Λ (pd_robust.yaml's)
  kv_nm_s_rad: 10.0         # kv (pd_robust.yaml's)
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
  learning_rate: 1000        # λ (srwnn.yaml: 3000, paper: 1300)
  initial_weight: 0.0        # weights start at zero
  projection: true           # keep ‖Ŵ‖ ≤ weight_norm_bound (bounded whatever r does)
  weight_norm_bound: 20.0    # [N·m]; 10× the largest friction swing
  adapt_wavelets: false      # adapting m, d, θ is an extension, off here
robust:
  gain_nm: 0.0               # off, as in srwnn_paper.yaml (why: see there)
  boundary_layer_rad_s: 0.0
