#include "stiction/core/pd_coulomb.h"

#include <cmath>

#include "stiction/core/validate.h"

namespace stiction::core {

void PdCoulombParams::Validate(const std::string& prefix) const {
  feedback.Validate(JoinKey(prefix, "feedback"));
  RequireNonNegative(JoinKey(prefix, "coulomb_nm"), coulomb_nm);
  RequirePositive(JoinKey(prefix, "velocity_smoothing_rad_s"), velocity_smoothing_rad_s);
}

PdCoulombCompensator::PdCoulombCompensator(const PdCoulombParams& params)
    : params_(params), error_(params.feedback) {
  params_.Validate();
}

ControlOutput PdCoulombCompensator::Update(const ControlInput& input, double servo_period_s) {
  ControlOutput out;
  if (RejectIfNotFinite(input, out)) return out;
  error_.Update(input, servo_period_s);
  out.tracking_error_rad = error_.error_rad();
  out.filtered_error_rad_s = error_.filtered_error_rad_s();
  out.friction_estimate_nm = params_.coulomb_nm * std::tanh(input.desired.velocity_rad_s /
                                                            params_.velocity_smoothing_rad_s);
  out.torque_nm = error_.FeedbackTorque(input) + out.friction_estimate_nm;
  last_output_ = out;
  return out;
}

void PdCoulombCompensator::Reset() {
  error_.Reset();
  last_output_ = ControlOutput{};
  rejected_inputs_ = 0;
}

}  // namespace stiction::core
