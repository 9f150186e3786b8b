#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "stiction/core/compensator_params.h"
#include "stiction/core/joint.h"
#include "stiction/core/metrics.h"
#include "stiction/core/trajectory.h"

namespace stiction::core {

/// One comparison lane: a compensator against its own copy of a joint,
/// tracking its own trajectory. `joint` and `trajectory` are always the ones
/// the lane runs: the scenario's (ScenarioParams::joint/trajectory) unless the
/// lane has its own (`own_joint`, `own_trajectory`; a multi-joint robot).
struct LaneSpec {
  std::string name;
  CompensatorParams compensator;
  std::string compensator_file;  // where it came from (for reports), may be empty
  JointParams joint;             // the plant this lane simulates
  TrajectoryParams trajectory;   // θd(t) this lane tracks
  std::string joint_file;        // where an own joint came from, may be empty
  bool own_joint{false};         // false: `joint` is a copy of the scenario's
  bool own_trajectory{false};    // false: `trajectory` is a copy of the scenario's
};

/// A comparison scenario: the joint and its conditions (load, drift), the
/// trajectory, the timing and the lanes. Lanes without a joint or trajectory
/// of their own see an identical joint (same parameters, same noise seed) on
/// the scenario's trajectory; load, drift, seed and timing are the scenario's
/// for every lane.
struct ScenarioParams {
  std::string name;
  std::string description;
  std::string source_file;
  double servo_period_s{0.001};
  double duration_s{30.0};
  /// Start of the window for error/torque figures; NaN = one trajectory
  /// period (TrajectoryParams::SettlingTime()) of the slowest lane.
  double steady_state_from_s{std::numeric_limits<double>::quiet_NaN()};
  std::uint64_t seed{1};
  JointParams joint;
  LoadParams load;
  std::vector<DriftEvent> drift;
  TrajectoryParams trajectory;
  std::vector<LaneSpec> lanes;

  void Validate() const;
  /// steady_state_from_s if set, else the longest SettlingTime() among the
  /// lanes' trajectories (the scenario's trajectory when there is no lane), so
  /// that every lane has run one period of its own motion before it is scored.
  double SteadyStateFrom() const;
  std::uint64_t Cycles() const;
};

/// Copies the scenario's joint and trajectory into every lane that has none
/// of its own (own_joint / own_trajectory false). The loader does this; code
/// that builds a scenario or changes scenario.joint/trajectory afterwards
/// calls it before running the lanes.
void InheritScenarioJointAndTrajectory(ScenarioParams& scenario);

/// A shorter (scale < 1) or longer run of the same experiment: the duration,
/// the steady-state window and every scheduled event (drift, load steps)
/// scaled by `scale`; the trajectory and the physics kept. What the suite's
/// --duration-scale/--short does, in process and on every DDS node alike.
/// Trajectory times (periods, step starts) are physics and stay as they are,
/// the scenario's and every lane's alike.
void ScaleTimes(ScenarioParams& scenario, double scale);

/// Everything recorded about one servo cycle k (t = k·Ts): the command τ(k)
/// computed from the measurement at t, and the state at t.
struct LaneSample {
  std::uint64_t cycle{0};
  double time_s{0.0};
  Setpoint desired;
  double position_rad{0.0};           // true θ
  double measured_position_rad{0.0};  // encoder
  double velocity_rad_s{0.0};         // true θ̇
  double tracking_error_rad{0.0};     // θd − θ (true)
  double filtered_error_rad_s{0.0};   // r as the compensator sees it
  double commanded_torque_nm{0.0};
  double applied_torque_nm{0.0};  // what the joint applied over [t, t+Ts]
  double friction_nm{0.0};        // true friction at t
  double friction_estimate_nm{0.0};
  double load_torque_nm{0.0};
  double bristle_state_rad{0.0};
  double weight_norm{std::numeric_limits<double>::quiet_NaN()};
};

/// Wall-clock source for timing the compensator (the core has no clock; the
/// caller injects one). Returns monotonic nanoseconds.
using MonotonicClockNs = std::int64_t (*)();

struct RunOptions {
  std::function<void(const LaneSample&)> on_sample;  // may be empty
  MonotonicClockNs clock{nullptr};                   // null: step time not measured
};

struct LaneResult {
  std::string name;
  std::string compensator;
  LaneMetrics metrics;
};

/// Runs one lane in process: for k = 0..N−1, θd(kTs) → measure θ → τ(k) →
/// plant.Step(τ, Ts), with the lane's joint and trajectory (lane.joint,
/// lane.trajectory) and the scenario's load, drift, seed and timing.
/// Deterministic for a scenario (seed included).
LaneResult RunLane(const ScenarioParams& scenario, const LaneSpec& lane,
                   const RunOptions& options = {});

}  // namespace stiction::core
