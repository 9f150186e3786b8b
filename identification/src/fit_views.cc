#include "stiction/identification/fit_views.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "stiction/core/friction_equations.h"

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
  const core::FrictionCoefficients<double> c = result.friction.Coefficients();
  const FittedJointTerms terms = JointTermsOf(result);
  const int substeps =
      result.simulation_substeps > 0 ? result.simulation_substeps : options.simulation_substeps;
  const std::size_t n = recording.size();
  double theta = recording.measured_position_rad.front();
  double velocity = 0.0;
  double bristle = 0.0;
  double friction = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    view.time_s.push_back(recording.time_s[k]);
    view.measured_position_rad.push_back(recording.measured_position_rad[k]);
    view.simulated_position_rad.push_back(theta);
    view.applied_torque_nm.push_back(recording.applied_torque_nm[k]);
    view.simulated_friction_nm.push_back(friction);
    if (k + 1 == n) break;
    const double ts = recording.time_s[k + 1] - recording.time_s[k];
    const double innovation = recording.measured_position_rad[k] - theta;
    if (view.observer_hz > 0.0) {  // LuGreSimulationResidual's gains
      constexpr double kTwoPi = 6.283185307179586;
      const double p = std::exp(-kTwoPi * view.observer_hz * ts);
      const double l2 = (1.0 - p) * (1.0 - p) / ts;
      theta += (2.0 - 2.0 * p - ts * l2) * innovation;
      velocity += l2 * innovation;
    }
    core::JointServoPeriod(terms.joint, terms.load, recording.applied_torque_nm[k], ts, substeps,
                           theta, velocity, [&](double a, double b, double v, double h) {
                             return core::LuGreImplicitSubstep(c, a, b, v, h, bristle, friction);
                           });
  }
  return view;
}

}  // namespace stiction::identification
