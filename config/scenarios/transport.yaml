# Transport: the paper's experiment over Fast DDS in real time (the suite runs
# it with --transport dds-realtime: one joint and one controller process per
# lane, the joint ticking on the wall clock at 1 kHz and applying the latest
# command it has, late or missing commands counted).
#
# Loss: suite.yaml runs this entry with drop_data_percent: 1 — the nodes move to
# the UDP-only profile (shared memory and data-sharing would bypass the loss)
# and their participants use Fast DDS's test_UDPv4Transport dropping 1 % of DATA
# messages (`stiction compare --drop-data-percent N` does the same by hand).
# Jitter is not injected: the test transport has no delay option; the run sees
# this machine's own scheduling jitter. 18 s (three periods) keeps the suite's
# wall time under a minute; the window starts after one period as usual.
# Lanes: pd, model, srwnn-tuned — 3 joints + 3 controllers at 1 kHz, which
# keep their periods on 2 cores (README "Real-time capacity": 0.3 % late
# wake-ups); the suite runs it without the recorder (recorder: false), whose
# share four lanes plus a recorder did not have (some runs stepped down,
# OVERLOAD). As root the nodes run SCHED_FIFO.
name: transport
description: "Paper sine over Fast DDS in real time (dds-realtime; 1 % DATA loss on UDP in the suite, no jitter injected)."
servo_period_s: 0.001
duration_s: 18.0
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
  - name: srwnn-tuned
    compensator: ../compensators/srwnn_tuned.yaml
