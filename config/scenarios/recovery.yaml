# Recovery: the paper's experiment in real time, every compensator, for the
# stall, restart and safe-state tests (tests/nodes/recovery_test.cc) and
# scripts/bench-recovery.sh. A stall is injected from the command line
# (`stiction compare --transport dds-realtime --inject-stall-ms 100
# --inject-stall-at-s 8`) or from outside (SIGSTOP/SIGCONT); the last full
# trajectory period, 12–18 s, is where each lane's peak error is compared
# with its in-process run.
# 5 joints + 5 controllers + a recorder at 1 kHz on 2 cores; as root the
# nodes run SCHED_FIFO (see README "Real-time capacity").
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
