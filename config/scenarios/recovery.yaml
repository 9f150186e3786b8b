# Recovery: the paper's experiment in real time, every compensator, for the
# stall, restart and safe-state tests (tests/nodes/recovery_test.cc) and
# scripts/bench-recovery.sh. A stall is injected from the command line
# (`stiction compare --transport dds-realtime --inject-stall-ms 100
# --inject-stall-at-s 8`) or from outside (SIGSTOP/SIGCONT); the last full
# trajectory period, 12–18 s, is where each lane's peak error is compared
# with its in-process run.
# 5 joints + 5 controllers + a recorder at 1 kHz on 2 cores; as root the
# nodes run SCHED_FIFO (see README "Real-time capacity").
# The srwnn lane here is the paper's fixed-scale network (srwnn_paper.yaml),
# not the suite's default self-scaling srwnn.yaml: the recovery matrix and its
# measured history (README "Recovery", sessions 5–9) are for that network, and
# on this one trajectory (A = 0.05 rad, T = 6 s, the nominal joint) its fixed
# scale is the right one. srwnn-tuned is the tuned variant of the same network.
name: recovery
description: "Paper sine in real time, every lane, for stall and restart recovery."
servo_period_s: 0.001
duration_s: 18.0
steady_state_from_s: 12.0
seed: 1
joint: ../joints/nominal.yaml
trajectory:
  type: sine
  amplitude_rad: 0.05
  period_s: 6.0
lanes:
  - name: pd
    compensator: ../compensators/pd.yaml
  - name: pd-robust
    compensator: ../compensators/pd_robust.yaml
  - name: model
    compensator: ../compensators/model_lugre.yaml
  - name: srwnn
    compensator: ../compensators/srwnn_paper.yaml
  - name: srwnn-tuned
    compensator: ../compensators/srwnn_tuned.yaml
