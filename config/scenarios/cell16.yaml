# A 16-joint cell: two 6-joint arms and a 4-axis base (torso), ONE lane per
# joint, each with its own joint and phase. Meant for `compare --transport
# dds-realtime` (issue 15: 16 joints at 1 kHz on 2 cores); it also runs in
# process.
#  - left arm:  the arm.yaml joints as they are (config/joints/arm_j1 … arm_j6:
#               Franka Emika Panda A1–A6 with the friction of Gaz et al., IEEE
#               RA-L 4(4) 2019; arm.yaml's header has the source and the LuGre
#               mapping);
#  - right arm: the same axes with friction 15 % higher (Fc, Fs, σ0, σ1, σ2
#               ×1.15; inertia and limits unchanged) — chosen, so that the two
#               arms differ as two units of one model do (run-in, temperature);
#  - base:      axes A1–A4 scaled ×2 (inertia, Fc, Fs, σ0, σ1, σ2 and torque
#               limit): a drive twice the size, same break-away deflection
#               Fs/σ0 and presliding damping ratio as the arm joint.
# Compensator: srwnn on every lane. It is the project's method and the
# heaviest compensator per step (wavelet network and weight update), so it is
# the honest load for a real-time capacity run; pd would understate it, and
# model lanes would need per-joint fits that do not exist yet (see arm.yaml).
# It is srwnn.yaml, the default srwnn lane, whose inputs scale themselves:
# these joints differ in inertia and friction by up to ×6, which the fixed
# scale of srwnn_paper.yaml (written for the nominal joint) does not cover.
# Measured in process (`stiction compare --scenario config/scenarios/cell16.yaml`):
# peak error 4.5e-5–4.0e-4 rad, 2.1–2.8× lower than with srwnn_paper.yaml on
# every lane, at the same peak torque.
# Trajectory: θd = 0.05 sin(2πt/6 + φ) + offset rad with offset = −0.05 sin φ,
# so θd(0) = 0: left arm joint k φ = (k−1)·60°, right arm the same + 180°
# (mirrored), base joint k φ = (k−1)·90°. Lanes override only phase_rad and
# offset_rad of the scenario's sine; their joints are files or inline maps.
name: cell16
description: "16 joints: two 6-joint Panda-friction arms and a 4-axis base, one srwnn lane per joint."
servo_period_s: 0.001
duration_s: 30.0
seed: 1
joint: ../joints/arm_j1.yaml
trajectory:
  type: sine
  amplitude_rad: 0.05
  period_s: 6.0
lanes:
  - name: left-j1
    joint: ../joints/arm_j1.yaml
    trajectory: {phase_rad: 0.000000, offset_rad: 0.000000}
    compensator: ../compensators/srwnn.yaml
  - name: left-j2
    joint: ../joints/arm_j2.yaml
    trajectory: {phase_rad: 1.047198, offset_rad: -0.043301}
    compensator: ../compensators/srwnn.yaml
  - name: left-j3
    joint: ../joints/arm_j3.yaml
    trajectory: {phase_rad: 2.094395, offset_rad: -0.043301}
    compensator: ../compensators/srwnn.yaml
  - name: left-j4
    joint: ../joints/arm_j4.yaml
    trajectory: {phase_rad: 3.141593, offset_rad: 0.000000}
    compensator: ../compensators/srwnn.yaml
  - name: left-j5
    joint: ../joints/arm_j5.yaml
    trajectory: {phase_rad: 4.188790, offset_rad: 0.043301}
    compensator: ../compensators/srwnn.yaml
  - name: left-j6
    joint: ../joints/arm_j6.yaml
    trajectory: {phase_rad: 5.235988, offset_rad: 0.043301}
    compensator: ../compensators/srwnn.yaml
  - name: right-j1
    joint:  # arm_j1.yaml with friction ×1.15
      inertia_kg_m2: 0.6057
      torque_limit_nm: 87.0
      friction:
        model: lugre
        sigma0_nm_rad: 680.4
        sigma1_nm_s_rad: 6.967
        sigma2_nm_s_rad: 0.6967
        coulomb_nm: 0.3140
        static_nm: 0.4082
        stribeck_velocity_rad_s: 0.01
    trajectory: {phase_rad: 3.141593, offset_rad: 0.000000}
    compensator: ../compensators/srwnn.yaml
  - name: right-j2
    joint:  # arm_j2.yaml with friction ×1.15
      inertia_kg_m2: 0.6057
      torque_limit_nm: 87.0
      friction:
        model: lugre
        sigma0_nm_rad: 1086.7
        sigma1_nm_s_rad: 8.804
        sigma2_nm_s_rad: 0.8804
        coulomb_nm: 0.5015
        static_nm: 0.6520
        stribeck_velocity_rad_s: 0.01
    trajectory: {phase_rad: 4.188790, offset_rad: 0.043301}
    compensator: ../compensators/srwnn.yaml
  - name: right-j3
    joint:  # arm_j3.yaml with friction ×1.15
      inertia_kg_m2: 0.4625
      torque_limit_nm: 87.0
      friction:
        model: lugre
        sigma0_nm_rad: 798.2
        sigma1_nm_s_rad: 6.593
        sigma2_nm_s_rad: 0.6593
        coulomb_nm: 0.3684
        static_nm: 0.4789
        stribeck_velocity_rad_s: 0.01
    trajectory: {phase_rad: 5.235988, offset_rad: 0.043301}
    compensator: ../compensators/srwnn.yaml
  - name: right-j4
    joint:  # arm_j4.yaml with friction ×1.15
      inertia_kg_m2: 0.4625
      torque_limit_nm: 87.0
      friction:
        model: lugre
        sigma0_nm_rad: 1593.9
        sigma1_nm_s_rad: 9.317
        sigma2_nm_s_rad: 0.9317
        coulomb_nm: 0.7357
        static_nm: 0.9564
        stribeck_velocity_rad_s: 0.01
    trajectory: {phase_rad: 0.000000, offset_rad: 0.000000}
    compensator: ../compensators/srwnn.yaml
  - name: right-j5
    joint:  # arm_j5.yaml with friction ×1.15
      inertia_kg_m2: 0.2055
      torque_limit_nm: 12.0
      friction:
        model: lugre
        sigma0_nm_rad: 1045.3
        sigma1_nm_s_rad: 5.030
        sigma2_nm_s_rad: 0.5030
        coulomb_nm: 0.4824
        static_nm: 0.6272
        stribeck_velocity_rad_s: 0.01
    trajectory: {phase_rad: 1.047198, offset_rad: -0.043301}
    compensator: ../compensators/srwnn.yaml
  - name: right-j6
    joint:  # arm_j6.yaml with friction ×1.15
      inertia_kg_m2: 0.2055
      torque_limit_nm: 12.0
      friction:
        model: lugre
        sigma0_nm_rad: 377.5
        sigma1_nm_s_rad: 3.023
        sigma2_nm_s_rad: 0.3023
        coulomb_nm: 0.1742
        static_nm: 0.2265
        stribeck_velocity_rad_s: 0.01
    trajectory: {phase_rad: 2.094395, offset_rad: -0.043301}
    compensator: ../compensators/srwnn.yaml
  - name: base-j1
    joint:  # arm_j1.yaml scaled ×2
      inertia_kg_m2: 1.2114
      torque_limit_nm: 174.0
      friction:
        model: lugre
        sigma0_nm_rad: 1183.3
        sigma1_nm_s_rad: 12.116
        sigma2_nm_s_rad: 1.2116
        coulomb_nm: 0.5462
        static_nm: 0.7100
        stribeck_velocity_rad_s: 0.01
    trajectory: {phase_rad: 0.000000, offset_rad: 0.000000}
    compensator: ../compensators/srwnn.yaml
  - name: base-j2
    joint:  # arm_j2.yaml scaled ×2
      inertia_kg_m2: 1.2114
      torque_limit_nm: 174.0
      friction:
        model: lugre
        sigma0_nm_rad: 1889.9
        sigma1_nm_s_rad: 15.311
        sigma2_nm_s_rad: 1.5311
        coulomb_nm: 0.8722
        static_nm: 1.1339
        stribeck_velocity_rad_s: 0.01
    trajectory: {phase_rad: 1.570796, offset_rad: -0.050000}
    compensator: ../compensators/srwnn.yaml
  - name: base-j3
    joint:  # arm_j3.yaml scaled ×2
      inertia_kg_m2: 0.9249
      torque_limit_nm: 174.0
      friction:
        model: lugre
        sigma0_nm_rad: 1388.1
        sigma1_nm_s_rad: 11.466
        sigma2_nm_s_rad: 1.1466
        coulomb_nm: 0.6407
        static_nm: 0.8329
        stribeck_velocity_rad_s: 0.01
    trajectory: {phase_rad: 3.141593, offset_rad: 0.000000}
    compensator: ../compensators/srwnn.yaml
  - name: base-j4
    joint:  # arm_j4.yaml scaled ×2
      inertia_kg_m2: 0.9249
      torque_limit_nm: 174.0
      friction:
        model: lugre
        sigma0_nm_rad: 2772.0
        sigma1_nm_s_rad: 16.203
        sigma2_nm_s_rad: 1.6203
        coulomb_nm: 1.2794
        static_nm: 1.6632
        stribeck_velocity_rad_s: 0.01
    trajectory: {phase_rad: 4.712389, offset_rad: 0.050000}
    compensator: ../compensators/srwnn.yaml
