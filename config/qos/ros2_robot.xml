<?xml version="1.0" encoding="UTF-8" ?>
<!--
  QoS of `stiction joint --interface ros2`, the robot side of a ros2_control
  loop (selected by the joint's ros-qos FILE and ros-profile NAME options as
  NAME_writer and NAME_reader; with interface ros2 the default is this file,
  profile ros2_robot). The endpoints live on the joint's participant, so its
  transports are those of the node's own QoS profile. The controller side is
  ros2_control.xml.

  What it stands in for (ros2_controllers, rclcpp):
  - /joint_states: joint_state_broadcaster publishes with
    rclcpp::SystemDefaultsQoS(): RELIABLE, KEEP_LAST, no deadline, no
    liveliness lease.
  - <controller>/commands: forward_command_controller (the base of
    effort_controllers/JointGroupEffortController) subscribes with
    rclcpp::SystemDefaultsQoS().keep_last(depth): the DDS default reader,
    BEST_EFFORT, VOLATILE, KEEP_LAST.

  Writer (ros2_robot_writer, joint states out): RELIABLE, VOLATILE,
  KEEP_LAST 1, no deadline, no lease. Reliable so that every ROS 2 reader
  matches it (`ros2 topic echo`, PlotJuggler and rclcpp's default QoS request
  RELIABLE; a best-effort writer would not match them); against a
  best-effort reader (stiction control's ros2_control_reader) the samples
  flow best effort. KEEP_LAST 1: at the servo rate only the newest state
  matters; a repair never resends a superseded state, and write() waits at
  most max_blocking_time (1 ms).

  Reader (ros2_robot_reader, efforts in): BEST_EFFORT, VOLATILE, KEEP_LAST 1,
  no deadline, no lease, as the forward command controller's. A best-effort
  volatile reader matches every writer (reliable or not, any durability).
  The joint watches the stream itself (command-timeout-ms: safe state, and a
  command whose source timestamp is older is rejected), not a QoS deadline.

  Data-sharing OFF: the types have sequences (unbounded).
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <data_writer profile_name="ros2_robot_writer">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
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
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="ros2_robot_reader">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>BEST_EFFORT</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
        <data_sharing>
          <kind>OFF</kind>
        </data_sharing>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>
  </profiles>
</dds>
