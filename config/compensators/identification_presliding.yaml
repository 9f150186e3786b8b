# Presliding identification: open-loop torque, θd ignored. From rest a slow
# triangle 0 → +A → −A → 0 at ramp_rate (the presliding hysteresis, whose
# quasi-static stiffness is σ0), then steps 0 → +S → 0 → −S → 0 held
# step_hold_s each (the bristle mode √(σ0/M), damped by σ1). A and S must stay
# below break-away (about Fs = 1.2 N·m on the nominal joint).
# Duration: 3·rest_s + 4·A/ramp_rate + 4·step_hold_s = 6.6 s.
type: torque-profile
torque_profile:
  peak_torque_nm: 0.6
  ramp_rate_nm_s: 0.5
  step_torque_nm: 0.3
  step_hold_s: 0.3
  rest_s: 0.2
