# A lane refers to a compensator file that does not exist.
name: missing-compensator
servo_period_s: 0.001
duration_s: 7.0
joint: ../../../config/joints/nominal.yaml
trajectory:
  type: sine
  amplitude_rad: 0.05
  period_s: 6.0
lanes:
  - name: pd
    compensator: no_such_compensator.yaml
