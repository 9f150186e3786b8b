# Friction drift: the nominal joint, whose Fc and Fs rise by 50 % and σ2 by
# 100 % at 10 s (temperature, lubrication), on the paper's sine. The model lane
# keeps the friction fitted on the nominal joint (the fit directory, see
# config/compensators/model_lugre.yaml); the SRWNN adapts. Both are reported
# side by side; nothing is asserted about which wins.
name: drift
description: "Paper sine; Fc, Fs +50 % and σ2 +100 % from 10 s; model fitted on the nominal joint."
servo_period_s: 0.001
duration_s: 30.0
seed: 1
joint: ../joints/nominal.yaml
drift:
  - start_s: 10.0
    coulomb_scale: 1.5
    static_scale: 1.5
    sigma2_scale: 2.0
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
