# The SRWNN compensator in the paper's configuration:
#   τ = f̂ + kv·r − β,  r = ė + Λe,  f̂ = Σ_j Ŵ_j Φ_j,  dŴ_j/dt = λ Φ_j r
# with Λ = 5, kv = 40, λ = 1300, weights starting at zero, inputs
# v = [e, ė, θd, θ̇d, θ̈d] and only the measured position fed back.
#
# How the paper's ambiguous layer sizes were read. The paper has N_i = 2
# "regression layer" neurons and N_j = 2 product neurons, and five inputs. We
# implement the canonical SRWNN (Yoo, Park, Choi): every input i has one
# self-recurrent wavelet node per product node j, so "2 recurrent neurons" is
# read as 2 per input (one for each of the 2 product nodes): 5 × 2 = 10 wavelet
# nodes φ_ij, Φ_j = Π_i φ_ij, y = Σ_j w_j Φ_j. Two adapted weights, as in the
# paper's weight-norm plot.
#
# How m, d, θ were chosen (the paper gives none). Inputs are divided by their
# peak value on the paper's trajectory (input_scale), so each x_i lies in
# [-1, 1]. Translations m = 0 centre every wavelet on the operating point;
# dilations d = 5 keep ψ between 0.96 and 1 over that range — the regime the
# paper's network is in with unscaled inputs (|v| ≪ 1 rad, so ψ(v) ≈ 1).
# Self-feedback θ = 0: on this joint every θ ≠ 0 we tried made tracking worse
# (θ = ±0.5: 4.4× instead of 6.1× at d = 3).
#
# What this configuration achieves here, and why it is short of the paper's
# 12.6×: with Φ_j ≤ 1 (ψ ≤ 1), the adaptation acts on r with a gain of at most
# λ·ΣΦ_j² ≤ 2λ = 2600 N·m/rad, and at each velocity reversal friction swings by
# about Fs + Fc ≈ 2 N·m, so the error peak after a reversal is bounded below by
# roughly 2 N·m / 2600 N·m/rad ≈ 7e-4 rad at Φ ≡ 1 and no anticipation. Measured
# on the nominal joint (stiction compare on config/scenarios/paper.yaml): 9.1×
# with this file; 11.4× at the limit d → ∞. srwnn_tuned.yaml raises λ to 3000.
type: srwnn
feedback:
  lambda_per_s: 5.0          # Λ
  kv_nm_s_rad: 40.0          # kv
  error_rate_filter_hz: 0.0  # ė: plain backward difference of e
network:
  inputs: [e, e_dot, theta_d, theta_d_dot, theta_d_ddot]
  # Peak of each signal on θd = 0.05 sin(2πt/6): e from the PD run (5e-3 rad),
  # ė (5e-2 rad/s), A = 0.05 rad, Aω = 0.0524 rad/s, Aω² = 0.0548 rad/s².
  input_scale: [0.005, 0.05, 0.05, 0.0524, 0.0548]
  product_nodes: 2
  # One row per input, one column per product node.
  translation: [[0, 0], [0, 0], [0, 0], [0, 0], [0, 0]]
  dilation: [[5, 5], [5, 5], [5, 5], [5, 5], [5, 5]]
  self_feedback: [[0, 0], [0, 0], [0, 0], [0, 0], [0, 0]]
  linear_terms: false        # no direct input→output terms (they destabilise the loop)
adaptation:
  learning_rate: 1300        # λ
  initial_weight: 0.0        # weights start at zero
  projection: true           # keep ‖Ŵ‖ ≤ weight_norm_bound (bounded whatever r does)
  weight_norm_bound: 20.0    # [N·m]; 10× the largest friction swing
  adapt_wavelets: false      # adapting m, d, θ is an extension, off in the paper
robust:
  # β = −εN·sgn(r). Off: on this joint kv·Ts/M = 2 puts the 1 ms loop near its
  # discrete stability edge (kv = 48 already chatters), and any εN ≥ 0.2 N·m with
  # a boundary layer narrower than 0.05 rad/s makes the torque chatter.
  gain_nm: 0.0
  boundary_layer_rad_s: 0.0
