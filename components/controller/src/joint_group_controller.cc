#include "stiction/controller/joint_group_controller.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace stiction::controller {

JointGroupController::JointGroupController(std::vector<LaneController> lanes,
                                           double steady_state_from_s, EffortFeedback effort)
    : lanes_(std::move(lanes)),
      steady_state_from_s_(steady_state_from_s),
      effort_(effort),
      efforts_nm_(lanes_.size(), 0.0),
      peak_error_rad_(lanes_.size(), 0.0),
      sent_nm_(lanes_.size(), 0.0) {}

JointGroupAction JointGroupController::Answer(const JointStateMap& map, bool resumed) {
  ++sequence_;
  if (map.run_id() != run_id_) {  // a new run of the robot's clock: nothing sent to it yet
    run_id_ = map.run_id();
    sent_last_ = false;
    shortest_dt_s_ = 0.0;
  }
  const double dt_s = map.dt_s();
  bool gap = false;
  if (dt_s > 0.0) {
    gap = shortest_dt_s_ > 0.0 && dt_s > kGapPeriods * shortest_dt_s_;
    shortest_dt_s_ = shortest_dt_s_ > 0.0 ? std::min(shortest_dt_s_, dt_s) : dt_s;
  }
  const bool published_last = sent_last_;
  sent_last_ = false;
  for (std::size_t i = 0; i < lanes_.size(); ++i) {
    LaneStateSample s;
    s.sequence = sequence_;
    s.time_s = map.time_s();
    s.source_id = map.run_id();  // a new run of the robot's clock restarts the lane
    s.measured_position_rad = map.positions_rad()[i];
    s.command_missing = resumed || gap;
    if (published_last && effort_ == EffortFeedback::kApplied && map.has_efforts()) {
      const double sent = sent_nm_[i];
      const double applied = map.efforts_nm()[i];
      if (applied == 0.0 && std::abs(sent) > kEffortToleranceNm) {
        s.safe_state = true;
      } else if (std::abs(applied - sent) >
                 kEffortToleranceNm + kEffortToleranceRatio * std::abs(sent)) {
        s.command_missing = true;
      }
    }
    const LaneAnswer a = lanes_[i].Update(s);
    if (a.action == LaneAction::kFinished) return JointGroupAction::kFinished;
    if (a.action != LaneAction::kAnswer) return JointGroupAction::kIgnored;
    efforts_nm_[i] = a.torque_nm;
    if (s.time_s >= steady_state_from_s_) {
      peak_error_rad_[i] =
          std::max(peak_error_rad_[i], std::abs(a.desired.position_rad - s.measured_position_rad));
    }
  }
  sent_nm_ = efforts_nm_;  // same size: no allocation
  sent_last_ = true;
  ++published_;
  return JointGroupAction::kPublish;
}

}  // namespace stiction::controller
