<?xml version="1.0" encoding="UTF-8" ?>
<!--
  QoS of `stiction control --interface ros2` against a ros2_control robot
  (selected by the controller's ros-qos FILE and ros-profile NAME options as
  NAME_reader and NAME_writer; default: this file, profile ros2_control).
  The endpoints live on the controller's participant, so its transports are
  those of the node's own QoS profile.

  What each side of a real robot offers (ros2_controllers, rclcpp):
  - /joint_states: joint_state_broadcaster publishes with
    rclcpp::SystemDefaultsQoS(), i.e. the DDS defaults of the robot's rmw
    (RELIABLE writer, KEEP_LAST; Fast DDS's default writer is also
    TRANSIENT_LOCAL), no deadline, no liveliness lease (AUTOMATIC, infinite).
    A node publishing with rclcpp's default QoS (depth 10) offers RELIABLE,
    VOLATILE, KEEP_LAST 10. Either way: no lease, so the control loop's
    reader (50 ms liveliness lease in control_loop.xml) would never match it.
  - <controller>/commands: forward_command_controller (the base of
    effort_controllers/JointGroupEffortController) subscribes with
    rclcpp::SystemDefaultsQoS().keep_last(depth), i.e. the DDS default
    reader: BEST_EFFORT, VOLATILE, KEEP_LAST. It keeps the newest message and
    applies it every update() until another arrives (there is no command
    timeout in that controller).

  Reader (ros2_control_reader, joint states in): BEST_EFFORT, VOLATILE,
  KEEP_LAST 1, no deadline, no lease. A best-effort volatile reader matches
  every writer (reliable or best effort, any durability; a RELIABLE reader
  would not match a best-effort writer, e.g. a broadcaster configured with
  SensorDataQoS). Best effort is also what a control loop wants: a lost state
  is superseded by the next one within one broadcaster period, and a
  retransmitted old state is worth nothing. The stream's freshness is watched
  by the node itself (command-timeout-ms), not by a QoS deadline.

  Writer (ros2_control_writer, efforts out): RELIABLE, VOLATILE, KEEP_LAST 1.
  A reliable writer matches both a best-effort reader (the forward command
  controller: the samples then flow best effort) and a reliable one
  (`ros2 topic echo`, a controller configured for reliable commands); a
  best-effort writer would match only the former. KEEP_LAST 1: only the
  newest effort matters, a repair never resends a superseded one, and
  write() never blocks on a slow reader for longer than max_blocking_time.
  Data-sharing OFF: the types have sequences (unbounded).
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <data_reader profile_name="ros2_control_reader">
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
    <data_writer profile_name="ros2_control_writer">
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
  </profiles>
</dds>
