# `e_ddot` is not a signal the SRWNN can take (theta_d_ddot is).
type: srwnn
feedback:
  lambda_per_s: 5.0
  kv_nm_s_rad: 40.0
network:
  inputs: [e, e_ddot]
  input_scale: [0.005, 0.05]
  product_nodes: 2
  translation: [[0, 0], [0, 0]]
  dilation: [[5, 5], [5, 5]]
  self_feedback: [[0, 0], [0, 0]]
adaptation:
  learning_rate: 1300
