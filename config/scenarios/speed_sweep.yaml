# Speed sweep: the base of the suite's `speed-sweep` entry (suite.yaml), which
# runs this scenario once per period T ∈ {2, 6, 20} s and amplitude
# A ∈ {0.005, 0.05, 0.5} rad of θd = A sin(2πt/T), nine runs, each named
# speed-sweep-T<T>s-A<A>. Peak desired speeds go from 1.6e-3 rad/s (T = 20 s,
# A = 0.005: deep in the Stribeck region, vs = 0.01 rad/s) to 1.6 rad/s
# (T = 2 s, A = 0.5: friction mostly viscous, inertia torque 0.1 N·m).
#
# What it shows: where each compensator's assumptions break. srwnn-paper and
# srwnn-tuned divide their inputs by the paper trajectory's peaks (A = 0.05,
# T = 6), so far from it their wavelets leave their flat region (ψ(x/5) at
# x ≫ 5 is ≈ 0) and they fall back towards the PD lane. The srwnn lane
# (srwnn.yaml) scales its inputs by their own running peaks and keeps its
# improvement in every cell (tests/core/closed_loop_test.cc holds it at ≥ 10×).
# The model lane's feedforward M̂θ̈d + F̂(θ̇d) carries over to any speed. Run on its own (`stiction compare --scenario speed_sweep.yaml`)
# it is the middle point, the paper's trajectory.
name: speed-sweep
description: "θd = A sin(2πt/T); the suite sweeps T ∈ {2, 6, 20} s × A ∈ {0.005, 0.05, 0.5} rad."
servo_period_s: 0.001
duration_s: 30.0
seed: 1
joint: ../joints/nominal.yaml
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
  - name: srwnn-paper
    compensator: ../compensators/srwnn_paper.yaml
  - name: srwnn-tuned
    compensator: ../compensators/srwnn_tuned.yaml
