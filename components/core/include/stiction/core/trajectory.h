#pragma once

#include <memory>
#include <string>
#include <vector>

#include "stiction/core/enum_names.h"

namespace stiction::core {

/// Desired motion at one instant.
struct Setpoint {
  double position_rad{0.0};         // θd
  double velocity_rad_s{0.0};       // θ̇d
  double acceleration_rad_s2{0.0};  // θ̈d
};

enum class TrajectoryType { kSine, kSmoothStep, kRamp, kMultiSine, kVelocitySweep };
/// `type:` of a trajectory map.
inline constexpr EnumName<TrajectoryType> kTrajectoryNames[] = {
    {TrajectoryType::kSine, "sine"},
    {TrajectoryType::kSmoothStep, "smooth-step"},
    {TrajectoryType::kRamp, "ramp"},
    {TrajectoryType::kMultiSine, "multi-sine"},
    {TrajectoryType::kVelocitySweep, "velocity-sweep"},
};
const char* TrajectoryName(TrajectoryType type);

struct SineComponent {
  double amplitude_rad{0.0};
  double period_s{1.0};
  double phase_rad{0.0};
};

/// The identification sweep's setpoint: constant-velocity plateaus at
/// log-spaced speeds from min to max (speeds_per_decade per decade; with
/// both_directions each speed is run forward, then backward). Each run starts
/// at rest, accelerates at max_acceleration_rad_s2 to v, holds v for
/// max(min_plateau_s, settle_distance_rad/|v|) capped at max_plateau_s, long
/// enough for the loop's lag (F/(kv·Λ)) and the bristle transient (a few g/σ0
/// of travel) to settle, decelerates to rest and dwells dwell_s. θ̈d is exactly
/// 0 on the plateaus, which is how the fit finds them.
struct VelocitySweepProfile {
  static constexpr int kMinSpeedsPerDecade = 1;
  static constexpr int kMaxSpeedsPerDecade = 100;
  double min_speed_rad_s{1e-4};
  double max_speed_rad_s{1.0};
  int speeds_per_decade{6};
  bool both_directions{true};
  double settle_distance_rad{3e-3};  // travel per plateau at low speed [rad]
  double min_plateau_s{1.5};
  double max_plateau_s{10.0};
  double max_acceleration_rad_s2{2.0};
  double dwell_s{0.5};  // at rest between runs [s]
  void Validate(const std::string& prefix = "trajectory") const;
  /// The plateau speeds in run order (signed) [rad/s].
  std::vector<double> Speeds() const;
  double PlateauTime(double speed_rad_s) const;
  /// Time from the start to the end of the last dwell [s].
  double Duration() const;
};

/// Trajectory parameters; which fields apply depends on `type`:
///  - sine:        θd = offset + A sin(2πt/T + φ)        (the paper: A = 0.05 rad, T = 6 s, φ = 0)
///  - smooth-step: from offset to offset + height, starting at start_s, over
///                 rise_time_s with a quintic blend (continuous θ̈d)
///  - ramp:        constant velocity `velocity_rad_s` from start_s, reached over
///                 accel_time_s with constant acceleration
///  - multi-sine:  θd = offset + Σ A_k sin(2πt/T_k + φ_k)
///  - velocity-sweep: the identification sweep (VelocitySweepProfile)
struct TrajectoryParams {
  TrajectoryType type{TrajectoryType::kSine};
  double offset_rad{0.0};
  double amplitude_rad{0.05};
  double period_s{6.0};
  double phase_rad{0.0};  // φ of the sine (default 0) [rad]
  double height_rad{0.0};
  double start_s{0.0};
  double rise_time_s{0.0};
  double velocity_rad_s{0.0};
  double accel_time_s{0.0};
  std::vector<SineComponent> components;
  VelocitySweepProfile sweep;
  void Validate(const std::string& prefix = "trajectory") const;
  /// Time after which the motion is periodic or settled: one period for
  /// periodic trajectories (the longest for multi-sine), the end of the step
  /// rise or of the acceleration phase otherwise. Used as the default start of
  /// the steady-state window.
  double SettlingTime() const;
  /// Where the trajectory ends (velocity-sweep: its duration); +inf for the
  /// others. A scenario must last at least this long.
  double EndTime() const;
};

/// θd(t) with its analytic derivatives.
class Trajectory {
 public:
  /// Validates; throws ValidationError.
  explicit Trajectory(const TrajectoryParams& params);
  Setpoint At(double time_s) const;
  const TrajectoryParams& params() const { return params_; }

 private:
  TrajectoryParams params_;
  /// velocity-sweep: start time and start position of each run.
  struct SweepRun {
    double start_s{0.0};
    double start_position_rad{0.0};
    double speed_rad_s{0.0};
    double accel_time_s{0.0};
    double plateau_s{0.0};
  };
  std::vector<SweepRun> sweep_runs_;
  void SweepAt(double time_s, Setpoint& s) const;
};

}  // namespace stiction::core
