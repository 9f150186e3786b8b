# A good scenario whose joint file is bad (Fs < Fc).
name: bad-joint
servo_period_s: 0.001
duration_s: 7.0
joint: joint_static_below_coulomb.yaml
trajectory:
  type: sine
  amplitude_rad: 0.05
  period_s: 6.0
lanes:
  - name: pd
    compensator: ../../../config/compensators/pd.yaml
