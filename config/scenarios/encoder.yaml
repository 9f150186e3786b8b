# Encoder: the paper's experiment measured through a realistic incremental
# encoder, 2^18 = 262144 counts/rev (2.4e-5 rad per count, about 1/200 of the
# PD lane's peak error) plus Gaussian noise σ = 2e-6 rad, with every lane as
# shipped (ė is the plain backward difference of the measured position).
#
# What it shows: the PD-type loop sits at kv·Ts/M = 40·0.001/0.02 = 2, the
# discrete stability edge of the 1 ms velocity loop, so the differentiated
# quantisation steps (one count in 1 ms is 0.024 rad/s, kv times that ≈ 1 N·m)
# are not damped: the commanded torque chatters (RMS torque ≈ 1.4 N·m instead of
# 0.84 N·m without an encoder, peaks ≈ 5 N·m). The chatter also acts as dither
# and lowers the stiction-induced error of some lanes; that is not a virtue of
# the compensator. encoder_filtered.yaml is the same joint with a low-pass on ė.
name: encoder
description: "Paper sine; encoder 2^18 counts/rev + 2e-6 rad noise; compensators as shipped (unfiltered ė)."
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
    compensator: ../compensators/pd.yaml
  - name: model
    compensator: ../compensators/model_lugre.yaml
  - name: srwnn
    compensator: ../compensators/srwnn.yaml
  - name: srwnn-tuned
    compensator: ../compensators/srwnn_tuned.yaml
