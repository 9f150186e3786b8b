#pragma once

// What the plots of a fit show (`stiction fit --plots DIR`), computed from the
// recordings and the fitted result: the static map's plateaus against the
// fitted curve, and each dynamic run replayed through the fitted model.

#include <string>
#include <vector>

#include "stiction/identification/fit.h"
#include "stiction/identification/recording.h"

namespace stiction::identification {

struct StaticMapView {
  /// Of every sweep recording, as the fit extracts them; with a usable fit,
  /// mean_torque_nm is the plateau's friction: the mean torque less the
  /// fitted joint terms C·v + K·mean θ + G·mean sin θ + L.
  std::vector<SweepPoint> points;
  /// The fitted steady-state curve F(v) = g(v)·sgn(v) + σ2·v over the points'
  /// speed range, both directions: (v [rad/s], F [N·m]).
  std::vector<std::pair<double, double>> curve;
};

/// Sweep points and fitted curve (empty points when no recording is a sweep).
StaticMapView StaticMap(const std::vector<Recording>& recordings, const FitResult& result,
                        const FitOptions& options);

/// One presliding or trajectory recording replayed through the fitted LuGre
/// joint, as the fit's residual (LuGreSimulationResidual) replays it: from
/// rest at θm(0), the applied torque held over each sample in
/// the fit's sub-steps (FitResult::simulation_substeps) of the plant's own
/// code (core::JointServoPeriod, core::LuGreImplicitSubstep) with the fitted
/// joint terms,
/// trajectories through the output-injection observer at observer_hz.
struct RunView {
  std::string source;
  RecordingKind kind{RecordingKind::kPresliding};
  double observer_hz{0.0};  // 0: pure simulation
  std::vector<double> time_s;
  std::vector<double> measured_position_rad;
  std::vector<double> simulated_position_rad;
  std::vector<double> applied_torque_nm;
  std::vector<double> simulated_friction_nm;  // F̂ at the end of each sample's hold
};

/// Throws std::invalid_argument unless the result is a usable LuGre fit with
/// an inertia estimate.
RunView ReplayRun(const Recording& recording, const FitResult& result, const FitOptions& options);

}  // namespace stiction::identification
