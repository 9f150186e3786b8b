# A 6-joint cobot arm: axes A1–A6 of a Franka Emika Panda, each joint on its
# own lane with its own inertia, LuGre friction, torque limit and trajectory
# phase, under pd, model and srwnn (18 lanes: j1-pd, j1-model, j1-srwnn, …).
# Joints are decoupled (each on the bench, link side unloaded): the study is
# low-speed friction per joint, not the arm's coupled rigid-body dynamics.
#
# Source of the friction: C. Gaz, M. Cognetti, A. Oliva, P. Robuffo Giordano,
# A. De Luca, "Dynamic Identification of the Franka Emika Panda Robot With
# Retrieval of Feasible Parameters Using Penalty-Based Optimization", IEEE
# Robotics and Automation Letters 4(4), pp. 4147–4154, 2019
# (doi 10.1109/LRA.2019.2931248). Their identified per-joint friction is
#   τf(q̇) = φ1 / (1 + exp(−φ2 (q̇ + φ3))) − φ1 / (1 + exp(−φ2 φ3))
# (the values as published with their model, FrankaEmikaPandaDynModel,
# get_FrictionTorque.m):
#   axis      A1       A2       A3       A4       A5       A6      (A7)
#   φ1 [N·m]  0.54615  0.87224  0.64068  1.2794   0.83904  0.30301 (0.56489)
#   φ2 [s/rad] 5.1181  9.0657   10.136   5.5903   8.3469   17.133  (10.336)
#   φ3 [rad/s] 0.039533 0.025882 -0.04607 0.036194 0.026226 -0.021047
# The Panda has 7 axes; the issue's arm has 6, so A7 (the flange) is dropped.
#
# How that maps onto LuGre (F = σ0 z + σ1 ż + σ2 v, g(v) = Fc + (Fs−Fc)e^{−(v/vs)²}):
#  - taken:   the sigmoid saturates at φ1(1−s0) forward and −φ1·s0 backward
#             (s0 = 1/(1+e^{−φ2φ3})); the mean of the two magnitudes is exactly
#             φ1/2, which is Fc. LuGre here is symmetric, so the direction
#             offset φ3 is dropped; φ2 only sets how smoothly their sign()
#             crosses zero (a fit of fast excitation data, not a low-speed
#             model) and has no LuGre counterpart.
#  - chosen:  Gaz et al. identify no Stribeck peak, no viscous term and no
#             presliding. Fs = 1.3·Fc and vs = 0.01 rad/s (the order of the
#             project's nominal joint, Fs/Fc = 1.41, vs = 0.01); σ0 = Fs / 0.6 mrad,
#             a presliding stiffness assumption (break-away after 0.6 mrad of
#             bristle deflection, as the nominal joint: 1.2 N·m / 2000 N·m/rad);
#             σ1 = 2·0.16·√(σ0·M), the nominal joint's presliding damping ratio
#             (0.16); σ2 = 0.1·σ1, a small viscous term so that the bristle
#             damping does not make the friction map active (LuGre passivity,
#             Barabanov & Ortega, IEEE TAC 2000: σ1 ≤ 4σ2·Fc/(Fs−Fc), here
#             4·0.1·Fc/(0.3·Fc) = 1.33 ≥ 1).
#  - inertia: M = the axis's reflected rotor inertia, Franka's FR3 data as
#             quoted in Drake's manipulation/models/franka_description README
#             (0.6057, 0.6057, 0.4625, 0.4625, 0.2055, 0.2055 kg·m²): the
#             drive alone, no link (pose-dependent) inertia.
#  - limit:   the Panda's joint torque limits, 87 N·m (A1–A4) and 12 N·m
#             (A5–A6), from Franka's control-parameter documentation.
# The joints are config/joints/arm_j1.yaml … arm_j6.yaml.
#
# Trajectory: the paper's θd = 0.05 sin(2πt/6 + φk) rad on every joint, with
# joint k's phase φk = (k−1)·60° and offset −0.05·sin φk, so that θd(0) = 0
# where every joint starts (the lanes override only phase_rad and offset_rad;
# see "per-lane trajectory" below). The srwnn lanes use srwnn.yaml, whose
# inputs scale themselves (any amplitude); measured in process, 18–20× better
# peak error than pd on every joint, where the fixed scale of srwnn_paper.yaml
# (written for A = 0.05 rad, T = 6 s and the nominal joint) gave 6.5–9.0×.
#
# Model lanes (jk-model) read fitted_arm_jk.yaml from the fit directory
# (config/compensators/model_arm_jk.yaml). `bash scripts/identify.sh build
# inproc out/identification arm` makes them, as a control engineer identifies
# a new joint: the shipped sweep and presliding experiments
# (config/scenarios/identification/) on each joint (`stiction excite --joint
# config/joints/arm_jk.yaml`), then `stiction fit --model lugre`. Two things
# size the experiments, written for the nominal joint (M = 0.02, Fs = 1.2
# N·m), for these joints:
#  - the sweep's loop: `excite` scales its kv with the joint's inertia (kv 5
#    for M 0.02 → 151.4 on A1/A2, 115.6 on A3/A4, 51.37 on A5/A6; Λ 400 /s
#    kept), which keeps the loop's poles (ωn 316 rad/s, ζ 0.40). Unscaled, M
#    30× the nominal gives ωn 57 rad/s and ζ 0.07: every plateau rings, its
#    settled half is 1e-6…2e-5 rad off a straight line where the steadiness
#    test allows ~1e-9 on this ideal encoder, and the fit found 0 steadily
#    sliding plateaus and refused to run; scaled, 28 of 50 on every joint;
#  - the presliding peak (0.6 N·m, above Fs on five of the six joints):
#    `excite --max-torque-nm` caps it at 0.35·φ1, i.e. 70 % of the published
#    sliding friction φ1/2 (the data sheet a user would have; the nominal
#    experiment's 0.6 N·m is 71 % of its Fc): 0.19, 0.31, 0.22, 0.45, 0.29,
#    0.11 N·m, under each joint's Fs.
# Every parameter is recovered within 0.01 % and the fit says it explains the
# data on all six (20 s wall for the six, in process, on a shared 2-core
# host); the model lanes are then 1048–1285× better than pd (see README,
# "Identification on the arm"). Without those fits, `stiction compare
# --scenario config/scenarios/arm.yaml --leave-out-unfitted` (and the suite)
# leave the model lanes out with a warning and run the 12 pd and srwnn lanes;
# without --leave-out-unfitted compare stops and names the missing fit.
# Never write the joints' true parameters into a fitted_arm_jk.yaml by hand.
#
# Per-lane keys: a lane's `joint:` (a file relative to this file, or an inline
# map) replaces the scenario's; its `trajectory:` is either a full trajectory
# map (with `type:`) or, as here, a partial override without `type:` whose
# keys replace the scenario trajectory's (only the keys of its type: for a
# sine offset_rad, amplitude_rad, period_s, phase_rad). Load, drift, seed and
# timing are the scenario's for every lane. All lanes have a 6 s period, so
# the steady-state window starts at 6 s (by default it starts after the
# longest period among the lanes).
name: arm
description: "6-joint cobot arm (Franka Emika Panda A1-A6, friction of Gaz et al. 2019), pd/model/srwnn per joint."
servo_period_s: 0.001
duration_s: 30.0
seed: 1
# The scenario's joint and trajectory: the defaults every lane below replaces.
joint: ../joints/arm_j1.yaml
trajectory:
  type: sine
  amplitude_rad: 0.05
  period_s: 6.0
lanes:
  - name: j1-pd
    joint: ../joints/arm_j1.yaml
    trajectory: {phase_rad: 0.000000, offset_rad: 0.000000}   # 0°
    compensator: ../compensators/pd.yaml
  - name: j1-model
    joint: ../joints/arm_j1.yaml
    trajectory: {phase_rad: 0.000000, offset_rad: 0.000000}   # 0°
    compensator: ../compensators/model_arm_j1.yaml
  - name: j1-srwnn
    joint: ../joints/arm_j1.yaml
    trajectory: {phase_rad: 0.000000, offset_rad: 0.000000}   # 0°
    compensator: ../compensators/srwnn.yaml
  - name: j2-pd
    joint: ../joints/arm_j2.yaml
    trajectory: {phase_rad: 1.047198, offset_rad: -0.043301}   # 60°
    compensator: ../compensators/pd.yaml
  - name: j2-model
    joint: ../joints/arm_j2.yaml
    trajectory: {phase_rad: 1.047198, offset_rad: -0.043301}   # 60°
    compensator: ../compensators/model_arm_j2.yaml
  - name: j2-srwnn
    joint: ../joints/arm_j2.yaml
    trajectory: {phase_rad: 1.047198, offset_rad: -0.043301}   # 60°
    compensator: ../compensators/srwnn.yaml
  - name: j3-pd
    joint: ../joints/arm_j3.yaml
    trajectory: {phase_rad: 2.094395, offset_rad: -0.043301}   # 120°
    compensator: ../compensators/pd.yaml
  - name: j3-model
    joint: ../joints/arm_j3.yaml
    trajectory: {phase_rad: 2.094395, offset_rad: -0.043301}   # 120°
    compensator: ../compensators/model_arm_j3.yaml
  - name: j3-srwnn
    joint: ../joints/arm_j3.yaml
    trajectory: {phase_rad: 2.094395, offset_rad: -0.043301}   # 120°
    compensator: ../compensators/srwnn.yaml
  - name: j4-pd
    joint: ../joints/arm_j4.yaml
    trajectory: {phase_rad: 3.141593, offset_rad: 0.000000}   # 180°
    compensator: ../compensators/pd.yaml
  - name: j4-model
    joint: ../joints/arm_j4.yaml
    trajectory: {phase_rad: 3.141593, offset_rad: 0.000000}   # 180°
    compensator: ../compensators/model_arm_j4.yaml
  - name: j4-srwnn
    joint: ../joints/arm_j4.yaml
    trajectory: {phase_rad: 3.141593, offset_rad: 0.000000}   # 180°
    compensator: ../compensators/srwnn.yaml
  - name: j5-pd
    joint: ../joints/arm_j5.yaml
    trajectory: {phase_rad: 4.188790, offset_rad: 0.043301}   # 240°
    compensator: ../compensators/pd.yaml
  - name: j5-model
    joint: ../joints/arm_j5.yaml
    trajectory: {phase_rad: 4.188790, offset_rad: 0.043301}   # 240°
    compensator: ../compensators/model_arm_j5.yaml
  - name: j5-srwnn
    joint: ../joints/arm_j5.yaml
    trajectory: {phase_rad: 4.188790, offset_rad: 0.043301}   # 240°
    compensator: ../compensators/srwnn.yaml
  - name: j6-pd
    joint: ../joints/arm_j6.yaml
    trajectory: {phase_rad: 5.235988, offset_rad: 0.043301}   # 300°
    compensator: ../compensators/pd.yaml
  - name: j6-model
    joint: ../joints/arm_j6.yaml
    trajectory: {phase_rad: 5.235988, offset_rad: 0.043301}   # 300°
    compensator: ../compensators/model_arm_j6.yaml
  - name: j6-srwnn
    joint: ../joints/arm_j6.yaml
    trajectory: {phase_rad: 5.235988, offset_rad: 0.043301}   # 300°
    compensator: ../compensators/srwnn.yaml
