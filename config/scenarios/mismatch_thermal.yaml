# The paper's experiment on a joint the fitted model cannot represent
# (config/joints/thermal.yaml: the nominal joint with friction that falls as the joint warms (a first-order thermal state); README, "Joints
# the fitted model cannot represent"). Lanes: pd, the model lane with a fit
# made on this joint (model_thermal.yaml reads fitted_thermal.yaml from the fit
# directory: scripts/identify.sh ... mismatch makes it; without it the lane is
# left out) and the self-scaling srwnn. The suite (suite.yaml) also tunes each
# of them here with stiction tune's search and runs the tuned lanes beside
# them (tuned-pd, tuned-model, tuned-srwnn).
name: mismatch-thermal
description: "The paper's sine θd = 0.05 sin(2πt/6) rad on the mismatch joint thermal.yaml; model fitted on that joint."
servo_period_s: 0.001
duration_s: 30.0
seed: 1
joint: ../joints/thermal.yaml
trajectory:
  type: sine
  amplitude_rad: 0.05
  period_s: 6.0
lanes:
  - name: pd
    compensator: ../compensators/pd.yaml
  - name: model
    compensator: ../compensators/model_thermal.yaml
  - name: srwnn
    compensator: ../compensators/srwnn.yaml
