# The lanes `stiction control --interface ros2` runs against
# cyclone_ros2_robot (tests/ecosystem/cyclone_ros2_robot.c) in
# Ros2Emulator.*, and, with `stiction compare --transport inproc`, the
# in-process reference: the robot's joint (both of its joints are alike) at
# the robot's 2 ms period, the paper's θd, two periods, the second one
# measured. Lane pd drives the robot's first joint, srwnn its second.
name: ros2-emulator
servo_period_s: 0.002
duration_s: 12.0
steady_state_from_s: 6.0
seed: 1
joint: cyclone_ros2_robot_joint.yaml
trajectory:
  type: sine
  amplitude_rad: 0.05
  period_s: 6.0
lanes:
  - name: pd
    compensator: ../../../config/compensators/pd_robust.yaml
  - name: srwnn
    compensator: srwnn_500hz.yaml
