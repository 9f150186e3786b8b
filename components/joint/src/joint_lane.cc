#include "stiction/joint/joint_lane.h"

#include <stiction/wire/stiction.h>

#include <cmath>
#include <utility>

#include "stiction/core/errors.h"

namespace stiction::joint {

void SafetyParams::Validate() const {
  if (!(command_timeout_s > 0.0) || !std::isfinite(command_timeout_s)) {
    throw core::ConfigError("safety.command_timeout_s = " + std::to_string(command_timeout_s) +
                            " must be > 0");
  }
  if (rearm_after_commands < 1) {
    throw core::ConfigError(
        "safety.rearm_after_commands = " + std::to_string(rearm_after_commands) + " must be >= 1");
  }
}

JointLane::JointLane(const core::ScenarioParams& scenario, const core::JointParams& joint,
                     std::string lane, std::uint32_t lane_id, const SafetyParams& safety)
    : lane_(std::move(lane)),
      lane_id_(lane_id),
      servo_period_s_(scenario.servo_period_s),
      cycles_(scenario.Cycles()),
      plant_(joint, scenario.load, scenario.drift, scenario.seed),
      gate_(
          CommandGateParams{lane_id, joint.torque_limit_nm,
                            static_cast<std::int64_t>(std::llround(safety.command_timeout_s * 1e9)),
                            safety.rearm_after_commands}) {
  safety.Validate();
}

bool JointLane::OfferLockstep(const GateCommand& cmd, CommandVerdict* verdict) {
  const CommandVerdict v = gate_.Screen(cmd, sequence_);
  if (verdict != nullptr) *verdict = v;
  if (v != CommandVerdict::kAccept) return false;
  if (cmd.answers_sequence != sequence_) {  // an older answer, never seen in time
    gate_.CountLateUnapplied();
    return false;
  }
  gate_.Apply(cmd);
  return true;
}

bool JointLane::OfferRealtime(const GateCommand& cmd, CommandVerdict* verdict) {
  const CommandVerdict v = gate_.Screen(cmd, sequence_);
  if (verdict != nullptr) *verdict = v;
  if (v == CommandVerdict::kAccept) {
    newest_ = cmd;
    have_newest_ = true;
    if (cmd.answers_sequence == sequence_) on_time_ = true;
  }
  return on_time_;
}

SafetyTransition JointLane::CloseWindow(std::int64_t now_ns, bool liveliness_lost) {
  const SafetyTransition t =
      gate_.CloseWindow(have_newest_ ? &newest_ : nullptr, sequence_, now_ns, liveliness_lost);
  have_newest_ = false;
  on_time_ = false;
  return t;
}

void JointLane::FillState(wire::JointState& s, std::int64_t stamp_ns) {
  const core::PlantState& p = plant_.state();
  s.sequence(sequence_);
  s.sim_time_s(p.time_s);
  s.source_stamp_ns(stamp_ns);
  s.measured_position_rad(plant_.MeasurePosition());
  s.true_position_rad(p.position_rad);
  s.true_velocity_rad_s(p.velocity_rad_s);
  s.applied_torque_nm(p.applied_torque_nm);
  s.commanded_torque_nm(p.commanded_torque_nm);
  s.friction_torque_nm(p.friction_nm);
  s.bristle_state_rad(p.bristle_state_rad);
  s.load_torque_nm(p.load_torque_nm);
  std::uint32_t flags = 0;
  if (gate_.safe()) flags |= wire::kFaultSafeState;
  if (p.torque_saturated) flags |= wire::kFaultTorqueSaturated;
  if (gate_.rejected_this_cycle()) flags |= wire::kFaultCommandRejectedLastCycle;
  if (gate_.late_this_cycle()) flags |= wire::kFaultCommandLate;
  if (gate_.missing_this_cycle()) flags |= wire::kFaultCommandMissing;
  if (gate_.controller_lost()) flags |= wire::kFaultControllerLost;
  if (!std::isfinite(p.position_rad) || !std::isfinite(p.velocity_rad_s)) {
    flags |= wire::kFaultNonFiniteState;
  }
  s.fault_flags(flags);
  // The per-cycle flags describe the cycle that just ended; once published
  // they start over for the next one.
  gate_.NextCycle();
  s.lane_id(lane_id_);
  const GateCounters& c = gate_.counters();
  s.late_commands(c.late);
  s.missing_commands(c.missing);
  s.rejected_commands(c.rejected);
  s.applied_commands(c.applied);
}

void JointLane::Step() {
  plant_.Step(gate_.TorqueToApply(), servo_period_s_);
  ++sequence_;
  ++stepped_;
}

JointLaneCounters JointLane::counters() const {
  const GateCounters& c = gate_.counters();
  JointLaneCounters out;
  out.cycles = stepped_;
  out.applied_commands = c.applied;
  out.late_commands = c.late;
  out.missing_commands = c.missing;
  out.rejected_commands = c.rejected;
  out.duplicate_commands = c.duplicates;
  out.safe_state_entries = c.safe_state_entries;
  return out;
}

}  // namespace stiction::joint
