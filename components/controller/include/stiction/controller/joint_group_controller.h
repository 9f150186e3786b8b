#pragma once

// The lanes of `stiction control --interface ros2` as one group, without DDS:
// each accepted sensor_msgs/JointState (mapped by JointStateMap) is one state
// for every lane, and the answer is one effort per lane in lane order, the
// std_msgs/Float64MultiArray an effort_controllers/JointGroupEffortController
// takes. The node feeds it from its reader; the unit tests feed it directly.

#include <cstdint>
#include <vector>

#include "stiction/controller/joint_state_map.h"
#include "stiction/controller/lane_controller.h"

namespace stiction::controller {

/// What JointGroupController::Answer() made of one accepted state.
enum class JointGroupAction {
  kPublish,   // every lane answered: efforts_nm() is the command to publish
  kIgnored,   // a lane ignored the state (LaneAction::kIgnore): publish nothing
  kFinished,  // a lane's run reached the scenario's duration: the run is over
};

/// One compensator lane per configured joint of the JointStateMap.
///
/// The lanes see the map's time (header.stamp since the first accepted
/// state), and its run_id() as the state's source, so a restarted robot
/// clock starts every lane a new run. The states are numbered 1, 2, ... in
/// the order they are answered. The command is all lanes' or none: when a
/// lane does not answer, nothing is published (the lanes before it in the
/// list have taken the state).
///
/// What the robot did with the last effort. A Float64MultiArray answers no
/// state and the robot sends no fault flags, so the group reads it from the
/// state itself, as a controller inside ros2_control reads its state
/// interfaces. JointState.effort (when the robot reports one per joint) is
/// the effort applied over the period before the state: if it is 0 where the
/// published effort was not (|τ| > kEffortToleranceNm), the joint applied
/// nothing (a safe state, or not armed yet) and the lane takes the state as
/// safe_state (reference on the joint, no adaptation, bumpless re-entry);
/// if it is otherwise further from the published effort than
/// kEffortToleranceNm + kEffortToleranceRatio·|τ|, the robot applied some
/// other effort (an older one) and the lane takes it as command_missing (no
/// adaptation on that interval). An interval longer than kGapPeriods times
/// the shortest one of the stream (states lost, the controller or the robot
/// stalled) is a command_missing too: the weight law integrates over one
/// period of its own output, not over a stretch in which the robot held an
/// older effort. Without efforts, or with EffortFeedback::kMeasured, every
/// published effort counts as applied.
///
/// Which robots report the applied effort: a simulator or mock_components
/// (the effort state interface mirrors the command), stiction's own
/// `joint --interface ros2`, the Cyclone robot emulator. A real drive's
/// effort state is usually a torque measurement (motor current · kt, or a
/// torque sensor): noisier than the tolerance, it would look like a held
/// command on every state and stop the SRWNN learning, so it is not read.
enum class EffortFeedback {
  kMeasured,  // JointState.effort is a measurement (or absent): not used
  kApplied,   // JointState.effort is the effort the robot applied over the period
};

class JointGroupController {
 public:
  static constexpr double kEffortToleranceNm = 1e-3;  // [N·m]
  static constexpr double kEffortToleranceRatio = 0.02;
  static constexpr double kGapPeriods = 2.5;
  /// `lanes[i]` drives the map's joint i. Peak errors count from
  /// `steady_state_from_s` of the map's time.
  JointGroupController(std::vector<LaneController> lanes, double steady_state_from_s,
                       EffortFeedback effort = EffortFeedback::kMeasured);

  /// Answers the state `map` accepted last. `resumed`: the first state after
  /// the stream went silent — the robot applied an older effort in between,
  /// so the lanes take it as a missing command (no adaptation on that
  /// interval). Never throws, never allocates.
  JointGroupAction Answer(const JointStateMap& map, bool resumed);

  /// Lane i's effort [N·m] of the last kPublish (within its torque limit).
  const std::vector<double>& efforts_nm() const { return efforts_nm_; }
  /// Lane i's peak |θd − θm| [rad] over the answered states from the
  /// steady-state start.
  const std::vector<double>& peak_error_rad() const { return peak_error_rad_; }
  const std::vector<LaneController>& lanes() const { return lanes_; }
  /// States answered by every lane (the commands to publish).
  std::uint64_t published() const { return published_; }

 private:
  std::vector<LaneController> lanes_;
  double steady_state_from_s_{0.0};
  EffortFeedback effort_{EffortFeedback::kMeasured};
  std::vector<double> efforts_nm_;
  std::vector<double> peak_error_rad_;
  std::vector<double> sent_nm_;  // lane i's effort of the last kPublish
  bool sent_last_{false};        // the state before this one was answered and published
  double shortest_dt_s_{0.0};    // the stream's shortest interval so far (0: none yet)
  std::uint64_t run_id_{0};
  std::uint64_t sequence_{0};
  std::uint64_t published_{0};
};

}  // namespace stiction::controller
