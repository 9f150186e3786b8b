#include "stiction/identification/fit_views.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "stiction/core/friction_equations.h"
#include "stiction/identification/cost_functors.h"

namespace stiction::identification {

StaticMapView StaticMap(const std::vector<Recording>& recordings, const FitResult& result,
                        const FitOptions& options) {
  StaticMapView view;
  for (const Recording& r : recordings) {
    if (ClassifyRecording(r, options.min_plateau_samples) != RecordingKind::kVelocitySweep) {
      continue;
    }
    const std::vector<SweepPoint> p =
        ExtractSweepPoints(r, options.settled_fraction, options.min_plateau_samples);
    view.points.insert(view.points.end(), p.begin(), p.end());
  }
  if (result.usable) {
    // The plateaus' friction: the mean torque less the fitted joint terms.
    const FittedJointTerms terms = JointTermsOf(result);
    for (SweepPoint& p : view.points) {
      p.mean_torque_nm -= terms.joint.viscous * p.velocity_rad_s +
                          terms.joint.stiffness * p.mean_position_rad +
                          terms.joint.gravity * p.mean_sin_position + terms.load.constant;
    }
  }
  double low = 1e-4;
  double high = 1.0;
  if (!view.points.empty()) {
    low = high = std::abs(view.points.front().velocity_rad_s);
    for (const SweepPoint& p : view.points) {
      low = std::min(low, std::abs(p.velocity_rad_s));
      high = std::max(high, std::abs(p.velocity_rad_s));
    }
  }
  if (!result.usable) return view;
  const core::FrictionCoefficients<double> c = result.friction.Coefficients();
  constexpr int kPoints = 200;
  for (int sign : {-1, 1}) {
    for (int i = 0; i <= kPoints; ++i) {
      const double a = sign < 0 ? kPoints - i : i;
      const double v = sign * low * std::pow(high / low, a / kPoints);
      view.curve.emplace_back(v, core::SteadyStateFriction(c, v));
    }
  }
  return view;
}

RunView ReplayRun(const Recording& recording, const FitResult& result, const FitOptions& options) {
  const ParameterEstimate* inertia = result.Find("inertia_kg_m2");
  if (!result.usable || result.friction.model != core::FrictionModelType::kLuGre ||
      inertia == nullptr) {
    throw std::invalid_argument("ReplayRun needs a usable LuGre fit with an inertia");
  }
  RunView view;
  view.source = recording.source;
  view.kind = ClassifyRecording(recording, options.min_plateau_samples);
  view.observer_hz =
      view.kind == RecordingKind::kTrajectory ? options.trajectory_observer_hz.back() : 0.0;
  // The fit's own residual at the estimate: θ̂_k = θm_k − r_k.
  const std::size_t n = recording.size();
  std::vector<double> periods(n, 0.0);
  for (std::size_t k = 0; k + 1 < n; ++k)
    periods[k] = recording.time_s[k + 1] - recording.time_s[k];
  if (n > 1) periods.back() = periods[n - 2];
  const int substeps =
      result.simulation_substeps > 0 ? result.simulation_substeps : options.simulation_substeps;
  const LuGreSimulationResidual residual(recording.applied_torque_nm,
                                         recording.measured_position_rad, periods, substeps, 1.0,
                                         view.observer_hz, result.richardson_extrapolation);
  const core::FrictionParams& f = result.friction;
  const double log_static[4] = {std::log(f.coulomb_nm), std::log(f.static_nm - f.coulomb_nm),
                                std::log(f.stribeck_velocity_rad_s), std::log(f.sigma2_nm_s_rad)};
  const double log_dynamic[3] = {std::log(f.sigma0_nm_rad), std::log(f.sigma1_nm_s_rad),
                                 std::log(inertia->estimate)};
  const FittedJointTerms terms = JointTermsOf(result);
  const double joint[4] = {terms.joint.viscous, terms.joint.stiffness, terms.joint.gravity,
                           terms.load.constant};
  std::vector<double> r(n);
  view.simulated_friction_nm.resize(n);
  residual.Simulate(log_static, log_dynamic, joint, r.data(), view.simulated_friction_nm.data());
  view.time_s = recording.time_s;
  view.measured_position_rad = recording.measured_position_rad;
  view.applied_torque_nm = recording.applied_torque_nm;
  for (std::size_t k = 0; k < n; ++k) {
    view.simulated_position_rad.push_back(recording.measured_position_rad[k] - r[k]);
  }
  return view;
}

}  // namespace stiction::identification
