# Identification experiment 3 of 3 (stiction excite --experiment trajectory):
# the paper's sine under the PD-type loop (Λ = 5, kv = 40), from rest, 30 s.
name: identification-trajectory
description: "The paper's sine under the PD-type loop, for whole-trajectory fits."
servo_period_s: 0.001
duration_s: 30.0
steady_state_from_s: 0.0
seed: 1
joint: ../../joints/nominal.yaml
trajectory:
  type: sine
  amplitude_rad: 0.05
  period_s: 6.0
lanes:
  - name: excite
    compensator: ../../compensators/pd.yaml
