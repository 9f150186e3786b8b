#pragma once

// Identification experiments for a real drive (`stiction excite --plan`):
// the velocity sweep's reference and the presliding torque profile as plain
// CSV a user plays on the drive or its controller, fitted to the drive's
// limits, and the README that says what to record.

#include <optional>
#include <string>
#include <vector>

#include "stiction/core/compensator.h"
#include "stiction/core/trajectory.h"

namespace stiction::identification {

/// The drive's limits; unset: the shipped experiments' values.
struct ExcitationLimits {
  std::optional<double> max_speed_rad_s;  // the sweep's fastest plateau
  /// The presliding profile's peak torque (its steps are half of it): keep it
  /// below the joint's break-away torque.
  std::optional<double> max_torque_nm;
  std::optional<double> duration_s;  // bound on each experiment's length
  double sample_rate_hz{1000.0};     // rows per second of the CSVs
  void Validate() const;
};

struct ExcitationPlan {
  core::VelocitySweepProfile sweep;
  core::TorqueProfileParams presliding;
  double sample_rate_hz{1000.0};
  /// What was changed to meet the limits, one line each.
  std::vector<std::string> adjustments;
};

/// Starts from the shipped experiments' sweep and torque profile and meets
/// the limits: max speed caps the sweep (speeds above it dropped); max torque
/// caps the presliding peak (steps at half the peak); a duration bound first
/// thins the sweep's speeds per decade, then raises its slowest speed, and
/// shortens the presliding ramps. Throws core::ValidationError whose key() is
/// the field of `limits` when a limit is out of range or no plan fits it (e.g.
/// a duration_s shorter than the presliding rests and holds).
ExcitationPlan PlanExcitation(const core::VelocitySweepProfile& sweep,
                              const core::TorqueProfileParams& presliding,
                              const ExcitationLimits& limits);

/// The presliding profile with its peak capped at `max_torque_nm` (steps at
/// most half the peak), as PlanExcitation does for a drive and `stiction
/// excite --max-torque-nm` for a simulated joint; a profile already below it
/// is returned unchanged. Appends what it changed to `adjustments` (if given).
/// Throws core::ValidationError (key max_torque_nm) on a non-positive torque.
core::TorqueProfileParams CapPreslidingTorque(const core::TorqueProfileParams& presliding,
                                              double max_torque_nm,
                                              std::vector<std::string>* adjustments = nullptr);

/// What experiment identifies a fitted parameter (by its name in FitResult),
/// for the message on a parameter the data could not identify: the static
/// ones need more steady sweep plateaus, σ0, σ1 and the inertia a presliding
/// run; "" for a name it does not know.
std::string ExperimentThatIdentifies(const std::string& parameter);

/// CSV texts: "time_s,position_rad,velocity_rad_s,acceleration_rad_s2" of the
/// sweep reference, "time_s,torque_nm" of the presliding profile, one row per
/// 1/sample_rate_hz from 0 to the end.
std::string SweepReferenceCsv(const ExcitationPlan& plan);
std::string PreslidingTorqueCsv(const ExcitationPlan& plan);
/// README.txt: the files, how to play them, what to record and at what rate,
/// and the fit command for the logs.
std::string ExcitationReadme(const ExcitationPlan& plan);

}  // namespace stiction::identification
