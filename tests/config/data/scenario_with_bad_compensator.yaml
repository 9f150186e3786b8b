# A good scenario whose second lane's compensator file is bad.
name: bad-compensator
servo_period_s: 0.001
duration_s: 7.0
joint: ../../../config/joints/nominal.yaml
trajectory:
  type: sine
  amplitude_rad: 0.05
  period_s: 6.0
lanes:
  - name: pd
    compensator: ../../../config/compensators/pd.yaml
  - name: srwnn
    compensator: compensator_unknown_network_input.yaml
