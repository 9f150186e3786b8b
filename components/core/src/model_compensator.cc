#include "stiction/core/model_compensator.h"

#include <cmath>

#include "stiction/core/validate.h"

namespace stiction::core {

const char* FrictionObserverName(FrictionObserverType type) {
  return NameOf(kFrictionObserverNames, type);
}

void ModelCompensatorParams::Validate(const std::string& prefix) const {
  feedback.Validate(JoinKey(prefix, "feedback"));
  RequireNonNegative(JoinKey(prefix, "inertia_kg_m2"), inertia_kg_m2);
  friction.Validate(JoinKey(prefix, "friction"));
  if (observer == FrictionObserverType::kLuGre && friction.model != FrictionModelType::kLuGre) {
    throw ValidationError(JoinKey(prefix, "observer"),
                          JoinKey(prefix, "observer") + " = lugre needs a lugre friction model, " +
                              "found " + JoinKey(prefix, "friction.model") + " = " +
                              FrictionModelName(friction.model) + " (use observer: static)");
  }
  if (observer_substeps < 1 || observer_substeps > 1000) {
    throw ValidationError(JoinKey(prefix, "observer_substeps"),
                          JoinKey(prefix, "observer_substeps") + " = " +
                              std::to_string(observer_substeps) + " must be in [1, 1000]");
  }
}

namespace {
// The static observer evaluates the steady-state curve of whatever was fitted.
FrictionParams ObserverFriction(const ModelCompensatorParams& p) {
  FrictionParams f = p.friction;
  if (p.observer == FrictionObserverType::kStatic && f.model == FrictionModelType::kLuGre) {
    f.model = FrictionModelType::kStribeck;
  }
  return f;
}
}  // namespace

ModelCompensator::ModelCompensator(const ModelCompensatorParams& params)
    : params_(params), error_(params.feedback) {
  params_.Validate();
  friction_ = MakeFrictionModel(ObserverFriction(params_));
  forecast_ = MakeFrictionModel(ObserverFriction(params_));
}

ControlOutput ModelCompensator::Update(const ControlInput& input, double servo_period_s) {
  ControlOutput out;
  if (RejectIfNotFinite(input, out)) return out;
  error_.Update(input, servo_period_s);
  const double velocity = input.desired.velocity_rad_s;
  const double h_s = servo_period_s / params_.observer_substeps;
  double friction_nm = 0.0;
  for (int i = 0; i < params_.observer_substeps; ++i) {
    friction_nm = friction_->StepAtVelocity(velocity, h_s);
  }
  out.tracking_error_rad = error_.error_rad();
  out.filtered_error_rad_s = error_.filtered_error_rad_s();
  out.friction_estimate_nm = friction_nm;
  const double feedback_nm = error_.FeedbackTorque(input);
  out.torque_nm =
      feedback_nm + params_.inertia_kg_m2 * input.desired.acceleration_rad_s2 + friction_nm;
  if (input.planned_reference != nullptr) Plan(*input.planned_reference, feedback_nm, out);
  last_output_ = out;
  return out;
}

void ModelCompensator::Plan(const ReferenceHorizon& reference, double feedback_nm,
                            ControlOutput& out) {
  const double h_s = reference.period_s / params_.observer_substeps;
  forecast_->set_bristle_state_rad(friction_->bristle_state_rad());
  for (int h = 0; h < kCommandHorizon; ++h) {
    const Setpoint& planned = reference.setpoints[static_cast<std::size_t>(h)];
    double friction_nm = 0.0;
    for (int i = 0; i < params_.observer_substeps; ++i) {
      friction_nm = forecast_->StepAtVelocity(planned.velocity_rad_s, h_s);
    }
    out.planned_torque_nm[static_cast<std::size_t>(h)] =
        feedback_nm + params_.inertia_kg_m2 * planned.acceleration_rad_s2 + friction_nm;
  }
  out.planned_periods = kCommandHorizon;
}

void ModelCompensator::Reset() {
  error_.Reset();
  friction_->Reset();
  last_output_ = ControlOutput{};
  rejected_inputs_ = 0;
}

double ModelCompensator::bristle_estimate_rad() const { return friction_->bristle_state_rad(); }

}  // namespace stiction::core
