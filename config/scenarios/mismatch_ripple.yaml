# The paper's experiment on a joint the fitted model cannot represent
# (config/joints/ripple.yaml: the nominal joint with gear-mesh friction ripple in θ (50 teeth); README, "Joints
# the fitted model cannot represent"). Lanes: pd, the model lane with a fit
# made on this joint (model_ripple.yaml reads fitted_ripple.yaml from the fit
# directory: scripts/identify.sh ... mismatch makes it; without it the lane is
# left out) and the self-scaling srwnn. The suite (suite.yaml) also tunes each
# of them here with stiction tune's search and runs the tuned lanes beside
# them (tuned-pd, tuned-model, tuned-srwnn).
name: mismatch-ripple
description: "The paper's sine θd = 0.05 sin(2πt/6) rad on the mismatch joint ripple.yaml; model fitted on that joint."
servo_period_s: 0.001
duration_s: 30.0
seed: 1
joint: ../joints/ripple.yaml
trajectory:
  type: sine
  amplitude_rad: 0.05
  period_s: 6.0
lanes:
  - name: pd
    compensator: ../compensators/pd.yaml
  - name: model
    compensator: ../compensators/model_ripple.yaml
  - name: srwnn
    compensator: ../compensators/srwnn.yaml
