# Load step: the paper's sine on the nominal joint, and at 12 s the magnetic
# powder brake of the paper's bench is switched on (brake_nm 0 → 0.4 N·m). A
# powder brake's torque is set by its coil current and opposes the motion
# (τ_brake = 0.4·tanh(θ̇ / 1e-3 rad/s)), so at every velocity reversal the joint
# now sees Fs + 0.4 N·m instead of Fs: about a third more friction-like torque
# that none of the compensators was told about. The model lane's fitted
# friction does not include the brake; the SRWNN has to re-adapt its weights.
# The steady-state window starts after one period (6 s), so it spans the step:
# the peak error shows the worst of before and after, the figures show both.
name: load
description: "Paper sine; powder-brake load 0 → 0.4 N·m (velocity-opposing) at 12 s."
servo_period_s: 0.001
duration_s: 30.0
seed: 1
joint: ../joints/nominal.yaml
load:
  brake_nm: 0.0
  brake_smoothing_rad_s: 0.001
  steps:
    - at_s: 12.0
      brake_nm: 0.4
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
