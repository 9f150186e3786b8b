# Encoder with a filtered error rate: the joint and encoder of encoder.yaml
# (2^18 counts/rev + 2e-6 rad noise), and every lane estimates ė through a
# first-order low-pass at 30 Hz (feedback.error_rate_filter_hz) instead of the
# plain backward difference. Otherwise the lanes are pd.yaml, model_lugre.yaml
# and srwnn_tuned.yaml, inline here (the shipped files stay the paper's), under
# the same lane names so the suite's table lines them up with encoder.yaml.
#
# Why 30 Hz: kv·Ts/M = 2 puts the unfiltered loop at its discrete stability
# edge, where the differentiated quantisation steps make the torque chatter.
# Measured on this scenario (pd lane, RMS torque / peak error): unfiltered
# 1.43 N·m / 4.3e-3 rad, 100 Hz 0.88 / 4.4e-3, 50 Hz 0.83 / 4.4e-3, 30 Hz
# 0.82 / 4.5e-3 rad; without an encoder 0.84 N·m. At 30 Hz the torque is as
# smooth as with an ideal encoder; the price is phase lag in the damping term,
# which costs the SRWNN some of its gain (17.6× instead of 20.3× without an
# encoder) and the peak torque rises (2.2 N·m against the PD lane's 1.3 N·m).
name: encoder-filtered
description: "As encoder, with ė low-passed at 30 Hz in every lane."
servo_period_s: 0.001
duration_s: 30.0
seed: 1
joint: ../joints/nominal.yaml
encoder:
  counts_per_rev: 262144
  noise_std_rad: 2.0e-6
trajectory:
  type: sine
  amplitude_rad: 0.05
  period_s: 6.0
lanes:
  - name: pd
    compensator:
      type: pd
      feedback: {lambda_per_s: 5.0, kv_nm_s_rad: 40.0, error_rate_filter_hz: 30.0}
  - name: model
    compensator:
      type: model
      feedback: {lambda_per_s: 5.0, kv_nm_s_rad: 40.0, error_rate_filter_hz: 30.0}
      inertia_kg_m2: 0.02
      observer: lugre
      fit: fitted_lugre.yaml  # in the fit directory (see model_lugre.yaml)
  - name: srwnn-tuned
    compensator:
      type: srwnn
      feedback: {lambda_per_s: 5.0, kv_nm_s_rad: 40.0, error_rate_filter_hz: 30.0}
      network:
        inputs: [e, e_dot, theta_d, theta_d_dot, theta_d_ddot]
        input_scale: [0.005, 0.05, 0.05, 0.0524, 0.0548]
        product_nodes: 2
        translation: [[0, 0], [0, 0], [0, 0], [0, 0], [0, 0]]
        dilation: [[5, 5], [5, 5], [5, 5], [5, 5], [5, 5]]
        self_feedback: [[0, 0], [0, 0], [0, 0], [0, 0], [0, 0]]
        linear_terms: false
      adaptation:
        learning_rate: 3000
        initial_weight: 0.0
        projection: true
        weight_norm_bound: 20.0
        adapt_wavelets: false
      robust: {gain_nm: 0.0, boundary_layer_rad_s: 0.0}
