#include "stiction/controller/lane_controller.h"

#include <algorithm>
#include <bitset>
#include <cmath>

#include "stiction/core/validate.h"

namespace stiction::controller {

void RecoveryParams::Validate(const std::string& prefix) const {
  core::RequirePositive(core::JoinKey(prefix, "time_constant_s"), time_constant_s);
  core::RequirePositive(core::JoinKey(prefix, "max_rate_rad_s"), max_rate_rad_s);
  core::RequirePositive(core::JoinKey(prefix, "delay_gain_scale"), delay_gain_scale);
  core::RequireAtMost(core::JoinKey(prefix, "delay_gain_scale"), delay_gain_scale, 1.0);
  core::RequireNonNegative(core::JoinKey(prefix, "delay_hold_s"), delay_hold_s);
  core::RequirePositive(core::JoinKey(prefix, "delay_ramp_s"), delay_ramp_s);
  core::RequireAtLeast(core::JoinKey(prefix, "delay_trigger_states"), delay_trigger_states, 1);
  core::RequireAtMost(core::JoinKey(prefix, "delay_trigger_states"), delay_trigger_states, 8);
}

double LaneController::GainScale(bool late, double dt_s) {
  late_history_ = static_cast<std::uint8_t>((late_history_ << 1U) | (late ? 1U : 0U));
  const bool delayed = late && std::bitset<8>(late_history_).count() >=
                                   static_cast<std::size_t>(recovery_.delay_trigger_states);
  if (delayed) {
    since_delay_s_ = 0.0;
    return recovery_.delay_gain_scale;
  }
  since_delay_s_ += dt_s;
  const double ramp = (since_delay_s_ - recovery_.delay_hold_s) / recovery_.delay_ramp_s;
  if (!(ramp < 1.0)) return 1.0;  // (and before any late state: since = ∞)
  const double g = recovery_.delay_gain_scale;
  return ramp <= 0.0 ? g : g + (1.0 - g) * ramp;
}

LaneController::LaneController(std::unique_ptr<core::Compensator> compensator,
                               const core::TrajectoryParams& trajectory, double servo_period_s,
                               std::uint64_t cycles, double torque_limit_nm,
                               const RecoveryParams& recovery)
    : compensator_(std::move(compensator)),
      trajectory_(trajectory),
      servo_period_s_(servo_period_s),
      cycles_(cycles),
      torque_limit_nm_(torque_limit_nm),
      recovery_(recovery) {
  recovery_.Validate();
  core::RequirePositive("servo_period_s", servo_period_s_);
  core::RequirePositive("joint.torque_limit_nm", torque_limit_nm_);
}

void LaneController::StartRun(std::uint64_t source_id) {
  if (source_id_ != 0) {
    retired_sources_[next_retired_] = source_id_;
    next_retired_ = (next_retired_ + 1) % retired_sources_.size();
  }
  source_id_ = source_id;
  compensator_->Reset();
  have_previous_ = false;
  clamped_last_ = false;
  recovering_ = false;
  was_safe_ = false;
  offset_rad_ = 0.0;
  offset_rate_rad_s_ = 0.0;
  since_delay_s_ = std::numeric_limits<double>::infinity();
  late_history_ = 0;
  gain_scale_ = 1.0;
}

core::Setpoint LaneController::Reference(const core::Setpoint& desired, const LaneStateSample& s,
                                         double dt_s) {
  if (s.safe_state && std::isfinite(s.measured_position_rad)) {
    // Nothing is applied: the reference follows the joint, position and
    // velocity (e = 0, ė = 0), so neither the error filter nor the adaptive
    // law accumulates an error no torque can act on, and at re-entry the
    // reference moves as the joint does.
    const double offset = s.measured_position_rad - desired.position_rad;
    offset_rate_rad_s_ = recovering_ ? (offset - offset_rad_) / dt_s : 0.0;
    offset_rad_ = offset;
    recovering_ = true;
  } else if (recovering_) {
    // Critically damped return of the offset x to 0, ẍ = −2ωẋ − ω²x with
    // ω = 1/τ, |ẋ| ≤ max_rate: a smooth path, no step in the reference's
    // position, velocity or acceleration (semi-implicit Euler; ω·Ts ≪ 1).
    const double omega = 1.0 / recovery_.time_constant_s;
    const double accel = -2.0 * omega * offset_rate_rad_s_ - omega * omega * offset_rad_;
    offset_rate_rad_s_ = std::clamp(offset_rate_rad_s_ + accel * dt_s, -recovery_.max_rate_rad_s,
                                    recovery_.max_rate_rad_s);
    offset_rad_ += offset_rate_rad_s_ * dt_s;
    // Back on θd: a nanoradian (far below one encoder count) at a crawl.
    if (std::abs(offset_rad_) < 1e-9 && std::abs(offset_rate_rad_s_) < 1e-6) {
      recovering_ = false;
      offset_rad_ = 0.0;
      offset_rate_rad_s_ = 0.0;
    }
  }
  if (!recovering_) return desired;  // exactly θd (the lockstep runs stay bit-identical)
  core::Setpoint reference = desired;
  reference.position_rad += offset_rad_;
  reference.velocity_rad_s += offset_rate_rad_s_;
  return reference;
}

LaneAnswer LaneController::Update(const LaneStateSample& s) {
  const bool same_source = s.source_id == source_id_;
  if (!same_source && s.source_id != 0) {
    if (std::find(retired_sources_.begin(), retired_sources_.end(), s.source_id) !=
        retired_sources_.end()) {
      ++counters_.ignored;  // a late sample of a joint run that has been replaced
      return {};
    }
    if (have_previous_ || source_id_ != 0) ++counters_.restarts;
    StartRun(s.source_id);
  }
  if (have_previous_ && s.sequence == previous_ && counters_.answered > 0) {
    ++counters_.repeated;
    LaneAnswer repeat = last_;
    repeat.action = LaneAction::kRepeat;
    return repeat;
  }
  if (have_previous_ && s.sequence < previous_) {
    ++counters_.ignored;
    return {};
  }
  const std::uint64_t k = s.sequence;
  const bool stamped = std::isfinite(s.time_s);
  const double time_s = stamped ? s.time_s : static_cast<double>(k) * servo_period_s_;
  if (stamped && have_previous_ && !(time_s > previous_time_s_)) {
    ++counters_.ignored;  // no interval to difference over
    return {};
  }
  const bool finished =
      stamped ? time_s >= static_cast<double>(cycles_) * servo_period_s_ : k >= cycles_;
  if (finished) {
    LaneAnswer finished_answer;
    finished_answer.action = LaneAction::kFinished;
    finished_answer.answers_sequence = k;
    return finished_answer;
  }
  // ė must be a difference over the real interval: one period, or more if
  // states were missed (real time); a stamped stream's own interval.
  const std::uint64_t gap = have_previous_ ? k - previous_ : 1;
  if (gap > 1) counters_.skipped += gap - 1;
  double dt_s = static_cast<double>(gap) * servo_period_s_;
  if (stamped && have_previous_) dt_s = time_s - previous_time_s_;
  previous_ = k;
  previous_time_s_ = time_s;
  have_previous_ = true;

  // The first safe state of an outage moves the reference onto the joint.
  const bool entering_safe = s.safe_state && !was_safe_;
  if (entering_safe) ++counters_.reentries;
  was_safe_ = s.safe_state;
  // What the weight law may integrate: the previous output, applied as
  // commanded. A held older command (missing or late answer) is a torque the
  // law did not compute either, so it counts as not applied for adaptation —
  // but the joint did apply a torque, so the reference is not re-seeded.
  const bool held = s.command_missing || s.command_late;
  const bool applied = !s.safe_state && !s.command_rejected && !held;
  if (s.safe_state || s.command_rejected) {
    ++counters_.not_applied;
  } else if (held) {
    ++counters_.held;
  }

  LaneAnswer answer;
  answer.action = LaneAction::kAnswer;
  answer.answers_sequence = k;
  answer.desired = trajectory_.At(time_s);
  answer.reference = Reference(answer.desired, s, dt_s);

  core::ControlInput input;
  input.desired = answer.reference;
  input.measured_position_rad = s.measured_position_rad;
  input.previous.applied = applied;
  input.previous.saturated = s.torque_saturated || clamped_last_;
  input.reference_reseeded = entering_safe && std::isfinite(s.measured_position_rad);
  gain_scale_ = GainScale(s.command_late, dt_s);
  if (gain_scale_ < 1.0) ++counters_.degraded;
  input.feedback_gain_scale = gain_scale_;
  // The planned-torque horizon needs the reference of the coming states: on
  // the servo clock θd((k+1+h)·Ts). Not on the re-entry path (its offset has
  // dynamics of its own), not for a stamped stream (no period to plan in) and
  // not for a compensator that plans nothing: there the joint holds.
  if (!stamped && !recovering_ && compensator_->plans_torque()) {
    horizon_.period_s = servo_period_s_;
    for (std::size_t h = 0; h < horizon_.setpoints.size(); ++h) {
      horizon_.setpoints[h] = trajectory_.At(static_cast<double>(k + 1 + h) * servo_period_s_);
    }
    input.planned_reference = &horizon_;
  }
  answer.output = compensator_->Update(input, dt_s);

  // Anti-windup at the limit: the joint applies at most the limit anyway, so
  // sending more only hides saturation from the adaptive law (and beyond
  // twice the limit the joint's gate would reject it).
  const double torque = answer.output.torque_nm;
  answer.clamped = std::abs(torque) > torque_limit_nm_;
  answer.torque_nm = std::clamp(torque, -torque_limit_nm_, torque_limit_nm_);
  clamped_last_ = answer.clamped;
  if (answer.clamped) ++counters_.clamped;
  // The plan is limited as the torque is; a non-finite one is not sent (the
  // joint would reject the whole command).
  const int periods = std::clamp(answer.output.planned_periods, 0, core::kCommandHorizon);
  bool plan_finite = true;
  for (int h = 0; h < periods; ++h) {
    const double planned = answer.output.planned_torque_nm[static_cast<std::size_t>(h)];
    plan_finite = plan_finite && std::isfinite(planned);
    answer.planned_torque_nm[static_cast<std::size_t>(h)] =
        std::clamp(planned, -torque_limit_nm_, torque_limit_nm_);
  }
  answer.planned_periods = plan_finite ? periods : 0;
  ++counters_.answered;
  last_ = answer;
  return answer;
}

}  // namespace stiction::controller
