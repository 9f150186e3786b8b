# The paper's experiment: θd = 0.05·sin(2πt/6) rad on the nominal joint, 30 s:
# the PD-type law alone, the model-based compensator with LuGre parameters
# fitted by Ceres (fitted_lugre.yaml in the fit directory: scripts/identify.sh
# writes out/identification/fitted_lugre.yaml first, `bash scripts/run-main.sh`
# does both; elsewhere, pass --fit-dir DIR), and the SRWNN compensator
# (paper: peak error 4.8e-3 rad with PD, 3.8e-4 rad with SRWNN): srwnn-paper
# is the paper's configuration (the reproduction), srwnn the default one whose
# inputs scale themselves (srwnn.yaml), srwnn-tuned the paper's with λ = 3000.
name: paper
description: "The paper's sine θd = 0.05 sin(2πt/6) rad on the nominal LuGre joint."
servo_period_s: 0.001
duration_s: 30.0
# steady_state_from_s defaults to one trajectory period (6 s).
seed: 1
joint: ../joints/nominal.yaml
trajectory:
  type: sine
  amplitude_rad: 0.05
  period_s: 6.0
lanes:
  - name: pd
    compensator: ../compensators/pd.yaml
  - name: pd-coulomb
    compensator: ../compensators/pd_coulomb.yaml
  - name: model
    compensator: ../compensators/model_lugre.yaml
  - name: srwnn
    compensator: ../compensators/srwnn.yaml
  - name: srwnn-paper
    compensator: ../compensators/srwnn_paper.yaml
  - name: srwnn-tuned
    compensator: ../compensators/srwnn_tuned.yaml
