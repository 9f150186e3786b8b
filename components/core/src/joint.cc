#include "stiction/core/joint.h"

#include <algorithm>
#include <cassert>
#include <cmath>

#include "stiction/core/joint_dynamics.h"
#include "stiction/core/validate.h"

namespace stiction::core {

namespace {
constexpr double kTwoPi = 6.283185307179586476925286766559;
}

void EncoderParams::Validate(const std::string& prefix) const {
  if (counts_per_rev < 0) {
    throw ValidationError(JoinKey(prefix, "counts_per_rev"),
                          JoinKey(prefix, "counts_per_rev") + " = " +
                              std::to_string(counts_per_rev) + " must be >= 0 (0: ideal)");
  }
  RequireNonNegative(JoinKey(prefix, "noise_std_rad"), noise_std_rad);
}

void LoadParams::Validate(const std::string& prefix) const {
  RequireFinite(JoinKey(prefix, "constant_nm"), constant_nm);
  RequireNonNegative(JoinKey(prefix, "brake_nm"), brake_nm);
  RequirePositive(JoinKey(prefix, "brake_smoothing_rad_s"), brake_smoothing_rad_s);
  double previous_s = -1.0;
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const std::string key = prefix + ".steps[" + std::to_string(i) + "]";
    RequireNonNegative(JoinKey(key, "at_s"), steps[i].at_s);
    if (!(steps[i].at_s > previous_s)) {
      throw ValidationError(JoinKey(key, "at_s"), JoinKey(key, "at_s") + " = " +
                                                      FormatValue(steps[i].at_s) +
                                                      " must be later than the previous step");
    }
    previous_s = steps[i].at_s;
    RequireFinite(JoinKey(key, "constant_nm"), steps[i].constant_nm);
    RequireNonNegative(JoinKey(key, "brake_nm"), steps[i].brake_nm);
  }
}

void DriftEvent::Validate(const std::string& prefix) const {
  RequireNonNegative(JoinKey(prefix, "start_s"), start_s);
  RequireNonNegative(JoinKey(prefix, "ramp_s"), ramp_s);
  RequirePositive(JoinKey(prefix, "coulomb_scale"), coulomb_scale);
  RequirePositive(JoinKey(prefix, "static_scale"), static_scale);
  RequirePositive(JoinKey(prefix, "sigma0_scale"), sigma0_scale);
  RequireNonNegative(JoinKey(prefix, "sigma1_scale"), sigma1_scale);
  RequireNonNegative(JoinKey(prefix, "sigma2_scale"), sigma2_scale);
  RequirePositive(JoinKey(prefix, "stribeck_velocity_scale"), stribeck_velocity_scale);
}

void JointParams::Validate(const std::string& prefix) const {
  RequirePositive(JoinKey(prefix, "inertia_kg_m2"), inertia_kg_m2);
  RequireNonNegative(JoinKey(prefix, "viscous_nm_s_rad"), viscous_nm_s_rad);
  RequireNonNegative(JoinKey(prefix, "stiffness_nm_rad"), stiffness_nm_rad);
  RequireFinite(JoinKey(prefix, "gravity_nm"), gravity_nm);
  RequirePositive(JoinKey(prefix, "torque_limit_nm"), torque_limit_nm);
  if (integration_substeps < 1 || integration_substeps > 10000) {
    throw ValidationError(JoinKey(prefix, "integration_substeps"),
                          JoinKey(prefix, "integration_substeps") + " = " +
                              std::to_string(integration_substeps) + " must be in [1, 10000]");
  }
  friction.Validate(JoinKey(prefix, "friction"));
  unmodelled_friction.Validate(JoinKey(prefix, "friction"), friction);
  encoder.Validate(JoinKey(prefix, "encoder"));
}

JointPlant::JointPlant(const JointParams& joint, const LoadParams& load,
                       std::vector<DriftEvent> drift, std::uint64_t seed)
    : joint_(joint), load_(load), drift_(std::move(drift)), seed_(seed) {
  joint_.Validate();
  load_.Validate();
  for (std::size_t i = 0; i < drift_.size(); ++i) {
    const std::string key = "drift[" + std::to_string(i) + "]";
    drift_[i].Validate(key);
    // The blend is linear, so valid end points keep every point of a ramp valid.
    DriftedFriction(drift_[i], 1.0).Validate(key + ".friction");
  }
  std::stable_sort(drift_.begin(), drift_.end(),
                   [](const DriftEvent& a, const DriftEvent& b) { return a.start_s < b.start_s; });
  friction_ = MakeJointFrictionModel(joint_.friction, joint_.unmodelled_friction);
  Reset();
}

void JointPlant::Reset() {
  friction_->set_params(joint_.friction);
  friction_->Reset();
  noise_rng_.seed(seed_);
  noise_.reset();
  constant_load_nm_ = load_.constant_nm;
  brake_nm_ = load_.brake_nm;
  next_load_step_ = 0;
  cycles_ = 0;
  state_ = PlantState{};
}

double JointPlant::MeasurePosition() {
  double reading = state_.position_rad;
  if (joint_.encoder.noise_std_rad > 0.0) {
    reading += joint_.encoder.noise_std_rad * noise_(noise_rng_);
  }
  if (joint_.encoder.counts_per_rev > 0) {
    const double quantum_rad = kTwoPi / static_cast<double>(joint_.encoder.counts_per_rev);
    reading = std::floor(reading / quantum_rad + 0.5) * quantum_rad;
  }
  return reading;
}

void JointPlant::ApplyDrift(double time_s) {
  // Scales are piecewise linear in time; the newest started event wins.
  const DriftEvent* active = nullptr;
  for (const DriftEvent& event : drift_) {
    if (event.start_s <= time_s) active = &event;
  }
  if (active == nullptr) return;
  const double progress =
      active->ramp_s > 0.0 ? std::min(1.0, (time_s - active->start_s) / active->ramp_s) : 1.0;
  friction_->set_params(DriftedFriction(*active, progress));
}

FrictionParams JointPlant::DriftedFriction(const DriftEvent& event, double progress) const {
  const DriftEvent* active = &event;
  const auto blend = [progress](double scale) { return 1.0 + (scale - 1.0) * progress; };
  FrictionParams p = joint_.friction;
  p.coulomb_nm *= blend(active->coulomb_scale);
  p.static_nm *= blend(active->static_scale);
  p.sigma0_nm_rad *= blend(active->sigma0_scale);
  p.sigma1_nm_s_rad *= blend(active->sigma1_scale);
  p.sigma2_nm_s_rad *= blend(active->sigma2_scale);
  p.stribeck_velocity_rad_s *= blend(active->stribeck_velocity_scale);
  if (p.model == FrictionModelType::kCoulombViscous) p.static_nm = p.coulomb_nm;
  return p;
}

void JointPlant::Step(double commanded_torque_nm, double servo_period_s) {
  // A broken invariant, not bad data: callers validate the period up front.
  assert(std::isfinite(servo_period_s) && servo_period_s > 0.0);
  if (!(servo_period_s > 0.0) || !std::isfinite(servo_period_s)) return;
  const double command = std::isfinite(commanded_torque_nm) ? commanded_torque_nm : 0.0;
  const double limit = joint_.torque_limit_nm;
  const double applied = std::clamp(command, -limit, limit);

  while (next_load_step_ < load_.steps.size() &&
         load_.steps[next_load_step_].at_s <= state_.time_s) {
    constant_load_nm_ = load_.steps[next_load_step_].constant_nm;
    brake_nm_ = load_.steps[next_load_step_].brake_nm;
    ++next_load_step_;
  }
  if (!drift_.empty()) ApplyDrift(state_.time_s);

  const JointCoefficients<double> coefficients{joint_.inertia_kg_m2, joint_.viscous_nm_s_rad,
                                               joint_.stiffness_nm_rad, joint_.gravity_nm};
  const LoadCoefficients<double> load_now{constant_load_nm_, brake_nm_,
                                          load_.brake_smoothing_rad_s};
  double theta = state_.position_rad;
  double v = state_.velocity_rad_s;
  JointServoPeriod(coefficients, load_now, applied, servo_period_s, joint_.integration_substeps,
                   theta, v, [this, &theta](double a, double b, double velocity, double h_s) {
                     // θ at the start of the sub-step: JointServoPeriod updates it in place.
                     friction_->set_position_rad(theta);
                     return friction_->SolveSubstep(a, b, velocity, h_s);
                   });
  const double load = LoadTorque(load_now, v);

  // t = k·Ts from an integer count: a sum of periods drifts by rounding and
  // would fire load steps and drift events a cycle late.
  ++cycles_;
  state_.time_s = static_cast<double>(cycles_) * servo_period_s;
  state_.position_rad = theta;
  state_.velocity_rad_s = v;
  state_.bristle_state_rad = friction_->bristle_state_rad();
  state_.friction_nm = friction_->friction_nm();
  state_.applied_torque_nm = applied;
  state_.commanded_torque_nm = command;
  state_.load_torque_nm = load;
  state_.torque_saturated = applied != command;
}

}  // namespace stiction::core
