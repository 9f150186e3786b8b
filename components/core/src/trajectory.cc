#include "stiction/core/trajectory.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "stiction/core/validate.h"

namespace stiction::core {

namespace {
constexpr double kTwoPi = 6.283185307179586476925286766559;

void AddSine(double amplitude, double period, double phase, double t, Setpoint& s) {
  const double w = kTwoPi / period;
  const double angle = w * t + phase;
  s.position_rad += amplitude * std::sin(angle);
  s.velocity_rad_s += amplitude * w * std::cos(angle);
  s.acceleration_rad_s2 -= amplitude * w * w * std::sin(angle);
}
}  // namespace

const char* TrajectoryName(TrajectoryType type) { return NameOf(kTrajectoryNames, type); }

void TrajectoryParams::Validate(const std::string& prefix) const {
  RequireFinite(JoinKey(prefix, "offset_rad"), offset_rad);
  switch (type) {
    case TrajectoryType::kSine:
      RequireFinite(JoinKey(prefix, "amplitude_rad"), amplitude_rad);
      RequirePositive(JoinKey(prefix, "period_s"), period_s);
      RequireFinite(JoinKey(prefix, "phase_rad"), phase_rad);
      break;
    case TrajectoryType::kSmoothStep:
      RequireFinite(JoinKey(prefix, "height_rad"), height_rad);
      RequireNonNegative(JoinKey(prefix, "start_s"), start_s);
      RequirePositive(JoinKey(prefix, "rise_time_s"), rise_time_s);
      break;
    case TrajectoryType::kRamp:
      RequireFinite(JoinKey(prefix, "velocity_rad_s"), velocity_rad_s);
      RequireNonNegative(JoinKey(prefix, "start_s"), start_s);
      RequireNonNegative(JoinKey(prefix, "accel_time_s"), accel_time_s);
      break;
    case TrajectoryType::kMultiSine:
      if (components.empty()) {
        throw ValidationError(JoinKey(prefix, "components"),
                              JoinKey(prefix, "components") + " must list at least one sine");
      }
      for (std::size_t i = 0; i < components.size(); ++i) {
        const std::string key = prefix + ".components[" + std::to_string(i) + "]";
        RequireFinite(JoinKey(key, "amplitude_rad"), components[i].amplitude_rad);
        RequirePositive(JoinKey(key, "period_s"), components[i].period_s);
        RequireFinite(JoinKey(key, "phase_rad"), components[i].phase_rad);
      }
      break;
    case TrajectoryType::kVelocitySweep:
      sweep.Validate(prefix);
      break;
  }
}

void VelocitySweepProfile::Validate(const std::string& prefix) const {
  RequirePositive(JoinKey(prefix, "min_speed_rad_s"), min_speed_rad_s);
  RequireAtLeastField(JoinKey(prefix, "max_speed_rad_s"), max_speed_rad_s,
                      JoinKey(prefix, "min_speed_rad_s"), min_speed_rad_s);
  if (speeds_per_decade < kMinSpeedsPerDecade || speeds_per_decade > kMaxSpeedsPerDecade) {
    throw ValidationError(JoinKey(prefix, "speeds_per_decade"),
                          JoinKey(prefix, "speeds_per_decade") + " = " +
                              std::to_string(speeds_per_decade) + " must be in [" +
                              std::to_string(kMinSpeedsPerDecade) + ", " +
                              std::to_string(kMaxSpeedsPerDecade) + "]");
  }
  RequirePositive(JoinKey(prefix, "settle_distance_rad"), settle_distance_rad);
  RequirePositive(JoinKey(prefix, "min_plateau_s"), min_plateau_s);
  RequireAtLeastField(JoinKey(prefix, "max_plateau_s"), max_plateau_s,
                      JoinKey(prefix, "min_plateau_s"), min_plateau_s);
  RequirePositive(JoinKey(prefix, "max_acceleration_rad_s2"), max_acceleration_rad_s2);
  RequireNonNegative(JoinKey(prefix, "dwell_s"), dwell_s);
}

std::vector<double> VelocitySweepProfile::Speeds() const {
  const double decades = std::log10(max_speed_rad_s / min_speed_rad_s);
  const int count = std::max(1, static_cast<int>(std::lround(decades * speeds_per_decade)));
  std::vector<double> speeds;
  for (int i = 0; i <= count; ++i) {
    const double v = min_speed_rad_s * std::pow(10.0, decades * i / count);
    speeds.push_back(v);
    if (both_directions) speeds.push_back(-v);
    if (max_speed_rad_s == min_speed_rad_s) break;
  }
  return speeds;
}

double VelocitySweepProfile::PlateauTime(double speed_rad_s) const {
  return std::clamp(settle_distance_rad / std::abs(speed_rad_s), min_plateau_s, max_plateau_s);
}

double VelocitySweepProfile::Duration() const {
  double total = 0.0;
  for (double v : Speeds()) {
    total += 2.0 * std::abs(v) / max_acceleration_rad_s2 + PlateauTime(v) + dwell_s;
  }
  return total;
}

double TrajectoryParams::EndTime() const {
  if (type == TrajectoryType::kVelocitySweep) return sweep.Duration();
  return std::numeric_limits<double>::infinity();
}

double TrajectoryParams::SettlingTime() const {
  switch (type) {
    case TrajectoryType::kSine:
      return period_s;
    case TrajectoryType::kSmoothStep:
      return start_s + rise_time_s;
    case TrajectoryType::kRamp:
      return start_s + accel_time_s;
    case TrajectoryType::kMultiSine: {
      double longest = 0.0;
      for (const SineComponent& c : components) longest = std::max(longest, c.period_s);
      return longest;
    }
    case TrajectoryType::kVelocitySweep:
      return 0.0;  // a sequence of transients: no settled window
  }
  return 0.0;
}

Trajectory::Trajectory(const TrajectoryParams& params) : params_(params) {
  params_.Validate();
  if (params_.type != TrajectoryType::kVelocitySweep) return;
  const VelocitySweepProfile& p = params_.sweep;
  double start_s = 0.0;
  double position_rad = params_.offset_rad;
  for (double v : p.Speeds()) {
    SweepRun run;
    run.start_s = start_s;
    run.start_position_rad = position_rad;
    run.speed_rad_s = v;
    run.accel_time_s = std::abs(v) / p.max_acceleration_rad_s2;
    run.plateau_s = p.PlateauTime(v);
    sweep_runs_.push_back(run);
    start_s += 2.0 * run.accel_time_s + run.plateau_s + p.dwell_s;
    position_rad += v * (run.accel_time_s + run.plateau_s);
  }
}

// Accelerate (constant θ̈d), hold v (θ̈d = 0 exactly), decelerate, dwell.
void Trajectory::SweepAt(double t, Setpoint& s) const {
  if (sweep_runs_.empty() || t <= 0.0) return;
  auto it = std::upper_bound(sweep_runs_.begin(), sweep_runs_.end(), t,
                             [](double time, const SweepRun& r) { return time < r.start_s; });
  const SweepRun& run = *std::prev(it);
  const double v = run.speed_rad_s;
  const double ta = run.accel_time_s;
  const double acc = v / ta;
  double tau = t - run.start_s;
  s.position_rad = run.start_position_rad;
  if (tau < ta) {
    s.position_rad += 0.5 * acc * tau * tau;
    s.velocity_rad_s = acc * tau;
    s.acceleration_rad_s2 = acc;
    return;
  }
  s.position_rad += 0.5 * v * ta;
  tau -= ta;
  if (tau < run.plateau_s) {
    s.position_rad += v * tau;
    s.velocity_rad_s = v;
    return;
  }
  s.position_rad += v * run.plateau_s;
  tau -= run.plateau_s;
  if (tau < ta) {
    s.position_rad += v * tau - 0.5 * acc * tau * tau;
    s.velocity_rad_s = v - acc * tau;
    s.acceleration_rad_s2 = -acc;
    return;
  }
  s.position_rad += 0.5 * v * ta;  // at rest until the next run
}

Setpoint Trajectory::At(double t) const {
  Setpoint s;
  s.position_rad = params_.offset_rad;
  switch (params_.type) {
    case TrajectoryType::kSine:
      AddSine(params_.amplitude_rad, params_.period_s, params_.phase_rad, t, s);
      break;
    case TrajectoryType::kMultiSine:
      for (const SineComponent& c : params_.components) {
        AddSine(c.amplitude_rad, c.period_s, c.phase_rad, t, s);
      }
      break;
    case TrajectoryType::kSmoothStep: {
      // Quintic blend p(u) = 10u³ − 15u⁴ + 6u⁵, u = (t − t0)/Tr ∈ [0, 1].
      const double rise = params_.rise_time_s;
      const double u = std::clamp((t - params_.start_s) / rise, 0.0, 1.0);
      const double inside = (u > 0.0 && u < 1.0) ? 1.0 : 0.0;
      const double u2 = u * u;
      const double u3 = u2 * u;
      s.position_rad += params_.height_rad * (10.0 * u3 - 15.0 * u3 * u + 6.0 * u3 * u2);
      s.velocity_rad_s = inside * params_.height_rad * 30.0 * u2 * (1.0 - u) * (1.0 - u) / rise;
      s.acceleration_rad_s2 =
          inside * params_.height_rad * 60.0 * u * (1.0 - u) * (1.0 - 2.0 * u) / (rise * rise);
      break;
    }
    case TrajectoryType::kRamp: {
      const double tau = t - params_.start_s;
      if (tau <= 0.0) break;
      const double v = params_.velocity_rad_s;
      const double ta = params_.accel_time_s;
      if (ta > 0.0 && tau < ta) {
        const double acc = v / ta;
        s.position_rad += 0.5 * acc * tau * tau;
        s.velocity_rad_s = acc * tau;
        s.acceleration_rad_s2 = acc;
      } else {
        s.position_rad += 0.5 * v * ta + v * (tau - ta);
        s.velocity_rad_s = v;
      }
      break;
    }
    case TrajectoryType::kVelocitySweep:
      SweepAt(t, s);
      break;
  }
  return s;
}

}  // namespace stiction::core
