#include "stiction/core/compensator.h"

#include <cmath>

#include "stiction/core/validate.h"

namespace stiction::core {

namespace {
constexpr double kTwoPi = 6.283185307179586476925286766559;
}

void FeedbackParams::Validate(const std::string& prefix) const {
  RequireNonNegative(JoinKey(prefix, "lambda_per_s"), lambda_per_s);
  RequirePositive(JoinKey(prefix, "kv_nm_s_rad"), kv_nm_s_rad);
  RequireNonNegative(JoinKey(prefix, "error_rate_filter_hz"), error_rate_filter_hz);
}

void FilteredError::Update(double desired_position_rad, double measured_position_rad,
                           double servo_period_s) {
  const double error = desired_position_rad - measured_position_rad;
  double raw_rate = 0.0;
  if (has_previous_) raw_rate = (error - error_rad_) / servo_period_s;
  if (params_.error_rate_filter_hz > 0.0 && has_previous_) {
    // Discrete first-order low-pass (exact for a held input).
    const double alpha = 1.0 - std::exp(-kTwoPi * params_.error_rate_filter_hz * servo_period_s);
    error_rate_rad_s_ += alpha * (raw_rate - error_rate_rad_s_);
  } else {
    error_rate_rad_s_ = raw_rate;
  }
  error_rad_ = error;
  has_previous_ = true;
  filtered_error_rad_s_ = error_rate_rad_s_ + params_.lambda_per_s * error_rad_;
}

void FilteredError::Update(const ControlInput& input, double servo_period_s) {
  if (input.reference_reseeded) Reset();
  Update(input.desired.position_rad, input.measured_position_rad, servo_period_s);
}

void FilteredError::Reset() {
  has_previous_ = false;
  error_rad_ = 0.0;
  error_rate_rad_s_ = 0.0;
  filtered_error_rad_s_ = 0.0;
}

bool Compensator::RejectIfNotFinite(const ControlInput& input, ControlOutput& held) {
  if (std::isfinite(input.measured_position_rad) && std::isfinite(input.desired.position_rad) &&
      std::isfinite(input.desired.velocity_rad_s) &&
      std::isfinite(input.desired.acceleration_rad_s2)) {
    return false;
  }
  ++rejected_inputs_;
  held = last_output_;
  held.input_rejected = true;
  held.planned_periods = 0;  // the plan was for the cycles after the last good input
  return true;
}

void PdCompensator::ValidateParams(const Params& params, const std::string& prefix) {
  params.Validate(JoinKey(prefix, "feedback"));
}

PdCompensator::PdCompensator(const FeedbackParams& params) : params_(params), error_(params) {
  params_.Validate();
}

ControlOutput PdCompensator::Update(const ControlInput& input, double servo_period_s) {
  ControlOutput out;
  if (RejectIfNotFinite(input, out)) return out;
  error_.Update(input, servo_period_s);
  out.tracking_error_rad = error_.error_rad();
  out.filtered_error_rad_s = error_.filtered_error_rad_s();
  out.torque_nm = error_.FeedbackTorque(input);
  last_output_ = out;
  return out;
}

void PdCompensator::Reset() {
  error_.Reset();
  last_output_ = ControlOutput{};
  rejected_inputs_ = 0;
}

void TorqueProfileParams::Validate(const std::string& prefix) const {
  RequirePositive(JoinKey(prefix, "peak_torque_nm"), peak_torque_nm);
  RequirePositive(JoinKey(prefix, "ramp_rate_nm_s"), ramp_rate_nm_s);
  RequireNonNegative(JoinKey(prefix, "step_torque_nm"), step_torque_nm);
  RequireNonNegative(JoinKey(prefix, "step_hold_s"), step_hold_s);
  RequireNonNegative(JoinKey(prefix, "rest_s"), rest_s);
}

double TorqueProfileParams::Duration() const {
  return 3.0 * rest_s + 4.0 * peak_torque_nm / ramp_rate_nm_s + 4.0 * step_hold_s;
}

double TorqueProfileParams::TorqueAt(double t) const {
  const double leg = peak_torque_nm / ramp_rate_nm_s;  // time from 0 to ±A
  t -= rest_s;
  if (t < 0.0) return 0.0;
  if (t < leg) return ramp_rate_nm_s * t;
  if (t < 3.0 * leg) return peak_torque_nm - ramp_rate_nm_s * (t - leg);
  if (t < 4.0 * leg) return -peak_torque_nm + ramp_rate_nm_s * (t - 3.0 * leg);
  t -= 4.0 * leg + rest_s;
  if (t < 0.0) return 0.0;
  const double levels[] = {step_torque_nm, 0.0, -step_torque_nm, 0.0};
  for (double level : levels) {
    if (t < step_hold_s) return level;
    t -= step_hold_s;
  }
  return 0.0;
}

void TorqueProfileCompensator::ValidateParams(const Params& params, const std::string& prefix) {
  params.Validate(JoinKey(prefix, "torque_profile"));
}

TorqueProfileCompensator::TorqueProfileCompensator(const TorqueProfileParams& params)
    : params_(params) {
  params_.Validate();
}

ControlOutput TorqueProfileCompensator::Update(const ControlInput& input, double servo_period_s) {
  ControlOutput out;
  if (RejectIfNotFinite(input, out)) return out;
  out.torque_nm = params_.TorqueAt(static_cast<double>(cycle_) * servo_period_s);
  out.tracking_error_rad = input.desired.position_rad - input.measured_position_rad;
  ++cycle_;
  last_output_ = out;
  return out;
}

void TorqueProfileCompensator::Reset() {
  cycle_ = 0;
  last_output_ = ControlOutput{};
  rejected_inputs_ = 0;
}

}  // namespace stiction::core
