<?xml version="1.0" encoding="UTF-8" ?>
<!--
  QoS of the joint's ROS 2 mirror (sensor_msgs/msg/JointState on
  rt/joint_states), selected by the joint's ros-qos FILE and ros-profile NAME
  options as NAME_writer (default: this file, profile ros2_mirror). The writer
  lives on the joint's participant, so its transports are those of the node's
  own QoS profile.

  The ROS 2 default QoS (rmw_qos_profile_default), which `ros2 topic echo`,
  PlotJuggler and Foxglove's ROS 2 bridge request: RELIABLE, VOLATILE,
  KEEP_LAST 10. A reliable keep-last writer drops its oldest sample when the
  history is full instead of blocking, so a slow ROS tool never delays the
  joint; max_blocking_time bounds write() anyway.

  Data-sharing OFF: the type has sequences (unbounded), which Fast DDS cannot
  share; saying so keeps it from trying. PREALLOCATED_WITH_REALLOC: payloads
  are reserved up front and only grow if a sample is larger (the joint's
  samples all have one joint, so they stop growing after the first).
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <data_writer profile_name="ros2_mirror_writer">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>10</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
          <max_blocking_time>
            <sec>0</sec>
            <nanosec>1000000</nanosec>
          </max_blocking_time>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
        <publishMode>
          <kind>SYNCHRONOUS</kind>
        </publishMode>
        <data_sharing>
          <kind>OFF</kind>
        </data_sharing>
      </qos>
      <times>
        <!-- Heartbeats every 50 ms (Fast DDS default: 3 s), so a sample lost
             on UDP is repaired while the writer still holds it: keep-last 10
             is 100 ms of history at 100 Hz in real time. -->
        <heartbeatPeriod>
          <sec>0</sec>
          <nanosec>50000000</nanosec>
        </heartbeatPeriod>
        <nackResponseDelay>
          <sec>0</sec>
          <nanosec>0</nanosec>
        </nackResponseDelay>
      </times>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
  </profiles>
</dds>
