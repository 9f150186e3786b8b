#pragma once

// `stiction control --interface ros2`: the lanes' compensators drive a
// ros2_control robot over plain DDS. sensor_msgs/JointState in (the robot's
// joint_state_broadcaster), std_msgs/Float64MultiArray efforts out (its
// effort_controllers/JointGroupEffortController), under the type and topic
// names ROS 2's rmw puts on the wire. The DDS-free parts are JointStateMap
// (names, arrays, stamps) and LaneController (one per joint).

#include <spdlog/logger.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "stiction/controller/controller_node.h"
#include "stiction/controller/joint_group_controller.h"
#include "stiction/controller/joint_state_map.h"
#include "stiction/dds/shutdown_signal.h"

namespace stiction::controller {

struct RosControlOptions {
  std::string joint_states_topic{"rt/joint_states"};
  std::string command_topic{"rt/effort_controller/commands"};
  /// The robot's joint of each lane, in lane order = the order of the
  /// effort controller's `joints:`; empty: the lane names.
  std::vector<std::string> joint_names;
  /// No accepted state for this long: stop publishing (logged once) until
  /// states return [s].
  double command_timeout_s{0.05};
  /// What the robot's JointState.effort is (JointGroupController): kApplied
  /// makes the lanes skip learning on states whose effort says the last
  /// command was not applied (a safe state, an older command held).
  EffortFeedback effort{EffortFeedback::kMeasured};
  std::string participant_profile;  // loaded profiles; empty: Fast DDS defaults
  std::string reader_profile;
  std::string writer_profile;
};

struct Ros2ControllerNodeOptions {
  core::ScenarioParams scenario;  // each lane's trajectory and joint (torque limit); duration
  std::vector<ControllerLaneOptions> lanes;
  RosControlOptions ros;
  std::uint32_t domain_id{0};
  double startup_timeout_s{30.0};  // bound on discovery of the robot's joint states
  double idle_exit_s{0.0};         // > 0: exit after this long without a state
  RecoveryParams recovery;
};

struct RosControlCounters {
  std::uint64_t states_received{0};
  JointStateMapCounters map;          // accepted and rejected states by verdict
  std::uint64_t ignored_by_lanes{0};  // accepted by the map, but not after the previous (lanes)
  std::uint64_t commands_published{0};
  std::uint64_t stream_timeouts{0};  // times the state stream went silent (publishing stopped)
};

struct Ros2LaneSummary {
  ControllerLaneSummary lane;
  std::string joint;           // the robot's joint name
  double peak_error_rad{0.0};  // max |θd − θm| over the scenario's steady-state window
};

struct Ros2ControllerRunSummary {
  std::vector<Ros2LaneSummary> lanes;
  RosControlCounters ros;
  bool completed{false};  // the robot's time reached the scenario's duration
  std::string stop_reason;
};

/// Runs options.lanes against a ros2_control robot: for each accepted
/// JointState it runs every lane's compensator once, with θd from the lane's
/// trajectory at the state's time (header.stamp since the first state) and
/// dt the real interval since the previous state, and publishes one
/// Float64MultiArray (data[i]: lane i's effort, limited to its joint's torque
/// limit [N·m]). Bad messages are logged (the first 10) and counted, never
/// answered. Ends when the robot's time reaches the scenario's duration, on
/// shutdown, or after idle_exit_s without a state. Throws before the loop
/// starts (bad options: core::ValidationError whose key() is the field of
/// `options`, e.g. "ros.command_timeout_s"; DDS errors; no robot within
/// startup_timeout_s);
/// never inside it.
Ros2ControllerRunSummary RunRos2ControllerNode(const Ros2ControllerNodeOptions& options,
                                               dds::ShutdownSignal& shutdown,
                                               std::shared_ptr<spdlog::logger> log);

}  // namespace stiction::controller
