#include "stiction/controller/joint_group_controller.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace stiction::controller {

JointGroupController::JointGroupController(std::vector<LaneController> lanes,
                                           double steady_state_from_s)
    : lanes_(std::move(lanes)),
      steady_state_from_s_(steady_state_from_s),
      efforts_nm_(lanes_.size(), 0.0),
      peak_error_rad_(lanes_.size(), 0.0) {}

JointGroupAction JointGroupController::Answer(const JointStateMap& map, bool resumed) {
  ++sequence_;
  for (std::size_t i = 0; i < lanes_.size(); ++i) {
    LaneStateSample s;
    s.sequence = sequence_;
    s.time_s = map.time_s();
    s.source_id = map.run_id();  // a new run of the robot's clock restarts the lane
    s.measured_position_rad = map.positions_rad()[i];
    s.command_missing = resumed;
    const LaneAnswer a = lanes_[i].Update(s);
    if (a.action == LaneAction::kFinished) return JointGroupAction::kFinished;
    if (a.action != LaneAction::kAnswer) return JointGroupAction::kIgnored;
    efforts_nm_[i] = a.torque_nm;
    if (s.time_s >= steady_state_from_s_) {
      peak_error_rad_[i] =
          std::max(peak_error_rad_[i], std::abs(a.desired.position_rad - s.measured_position_rad));
    }
  }
  ++published_;
  return JointGroupAction::kPublish;
}

}  // namespace stiction::controller
