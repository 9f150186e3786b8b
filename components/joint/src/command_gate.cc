#include "stiction/joint/command_gate.h"

#include <algorithm>
#include <cmath>

namespace stiction::joint {

const char* CommandVerdictName(CommandVerdict verdict) {
  switch (verdict) {
    case CommandVerdict::kAccept:
      return "accepted";
    case CommandVerdict::kOtherLane:
      return "from another lane";
    case CommandVerdict::kNotFinite:
      return "not finite";
    case CommandVerdict::kBeyondLimit:
      return "beyond twice the torque limit";
    case CommandVerdict::kStale:
      return "stale sequence";
    case CommandVerdict::kDuplicate:
      return "duplicate of the applied answer";
    case CommandVerdict::kFuture:
      return "answers a state not yet published";
  }
  return "?";
}

double MissingCommandTorque(const GateCommand& last, std::uint64_t periods_ahead) {
  if (last.planned_periods == 0 || periods_ahead == 0) return last.torque_nm;
  const std::uint64_t h = std::min<std::uint64_t>(periods_ahead, last.planned_periods);
  return last.planned_torque_nm[static_cast<std::size_t>(h - 1)];
}

CommandVerdict CommandGate::Check(const GateCommand& cmd, std::uint64_t current_sequence) const {
  if (cmd.lane_id != params_.lane_id) return CommandVerdict::kOtherLane;
  if (!std::isfinite(cmd.torque_nm)) return CommandVerdict::kNotFinite;
  if (cmd.planned_periods > cmd.planned_torque_nm.size()) return CommandVerdict::kNotFinite;
  for (std::size_t h = 0; h < cmd.planned_periods; ++h) {
    if (!std::isfinite(cmd.planned_torque_nm[h])) return CommandVerdict::kNotFinite;
  }
  // Up to twice the limit a command is a controller in saturation: the drive
  // applies the limit (the plant clamps; kFaultTorqueSaturated says so).
  // Rejecting it would leave a joint that comes out of its safe state with a
  // large error unable ever to re-arm. Beyond that it is garbage.
  const double reject_above_nm = kRejectAboveLimitFactor * params_.torque_limit_nm;
  if (std::abs(cmd.torque_nm) > reject_above_nm) return CommandVerdict::kBeyondLimit;
  for (std::size_t h = 0; h < cmd.planned_periods; ++h) {
    if (std::abs(cmd.planned_torque_nm[h]) > reject_above_nm) return CommandVerdict::kBeyondLimit;
  }
  if (have_applied_ && cmd.answers_sequence == last_answered_ &&
      cmd.torque_nm == last_applied_.torque_nm) {
    return CommandVerdict::kDuplicate;
  }
  if (have_applied_ && cmd.answers_sequence <= last_answered_) return CommandVerdict::kStale;
  if (cmd.answers_sequence > current_sequence) return CommandVerdict::kFuture;
  return CommandVerdict::kAccept;
}

CommandVerdict CommandGate::Screen(const GateCommand& cmd, std::uint64_t current_sequence) {
  const CommandVerdict verdict = Check(cmd, current_sequence);
  if (verdict == CommandVerdict::kDuplicate) {
    ++counters_.duplicates;
  } else if (verdict != CommandVerdict::kAccept) {
    ++counters_.rejected;
    rejected_this_cycle_ = true;
    fresh_streak_ = 0;
  }
  return verdict;
}

void CommandGate::Reject() {
  ++counters_.rejected;
  rejected_this_cycle_ = true;
  fresh_streak_ = 0;
}

void CommandGate::Apply(const GateCommand& cmd) {
  last_applied_ = cmd;
  plan_period_ = 0;
  held_torque_nm_ = cmd.torque_nm;
  last_answered_ = cmd.answers_sequence;
  have_applied_ = true;
  ++counters_.applied;
}

void CommandGate::StartDisarmed(std::int64_t now_ns) {
  safe_ = true;
  fresh_streak_ = 0;
  last_valid_ns_ = now_ns;
}

SafetyTransition CommandGate::CloseWindow(const GateCommand* newest, std::uint64_t k,
                                          std::int64_t now_ns, bool liveliness_lost) {
  if (newest != nullptr) {
    const bool on_time = newest->answers_sequence == k;
    if (!on_time) {
      ++counters_.late;
      late_this_cycle_ = true;
    }
    Apply(*newest);
    // A late answer to state j < k is applied in period k: its plan says
    // what it would command k − j periods on (no plan: its torque, as before).
    if (!on_time) {
      plan_period_ = k - newest->answers_sequence;
      held_torque_nm_ = MissingCommandTorque(last_applied_, plan_period_);
    }
    last_valid_ns_ = now_ns;
    fresh_streak_ = on_time ? fresh_streak_ + 1 : 0;
  } else {
    ++counters_.missing;
    missing_this_cycle_ = true;
    // No answer to state k: the joint plays the plan of the last command
    // (its held torque if it has none) — counted missing all the same.
    ++plan_period_;
    if (have_applied_) held_torque_nm_ = MissingCommandTorque(last_applied_, plan_period_);
    fresh_streak_ = 0;
  }
  controller_lost_ = liveliness_lost || now_ns - last_valid_ns_ > params_.command_timeout_ns;
  if (!safe_ && controller_lost_) {
    safe_ = true;
    ++counters_.safe_state_entries;
    return SafetyTransition::kEnteredSafeState;
  }
  if (safe_ && !controller_lost_ && fresh_streak_ >= params_.rearm_after_commands) {
    safe_ = false;
    return SafetyTransition::kArmed;
  }
  return SafetyTransition::kNone;
}

}  // namespace stiction::joint
