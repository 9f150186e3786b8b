#include "stiction/core/scenario.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "stiction/core/validate.h"

namespace stiction::core {

void ScaleTimes(ScenarioParams& s, double scale) {
  if (scale == 1.0) return;
  s.steady_state_from_s = s.SteadyStateFrom() * scale;
  s.duration_s *= scale;
  for (DriftEvent& d : s.drift) {
    d.start_s *= scale;
    d.ramp_s *= scale;
  }
  for (LoadStep& step : s.load.steps) step.at_s *= scale;
}

void InheritScenarioJointAndTrajectory(ScenarioParams& s) {
  for (LaneSpec& lane : s.lanes) {
    if (!lane.own_joint) lane.joint = s.joint;
    if (!lane.own_trajectory) lane.trajectory = s.trajectory;
  }
}

void ScenarioParams::Validate() const {
  RequirePositive("servo_period_s", servo_period_s);
  RequireAtMost("servo_period_s", servo_period_s, 1.0);
  RequirePositive("duration_s", duration_s);
  if (duration_s / servo_period_s > 1e9) {
    throw ValidationError("duration_s", "duration_s = " + FormatValue(duration_s) +
                                            " is more than 1e9 servo periods");
  }
  if (!std::isnan(steady_state_from_s)) {
    RequireNonNegative("steady_state_from_s", steady_state_from_s);
  }
  if (!(SteadyStateFrom() < duration_s)) {
    throw ValidationError("steady_state_from_s",
                          "steady_state_from_s = " + FormatValue(SteadyStateFrom()) +
                              " must be < duration_s = " + FormatValue(duration_s));
  }
  joint.Validate("joint");
  load.Validate("load");
  for (std::size_t i = 0; i < drift.size(); ++i) {
    drift[i].Validate("drift[" + std::to_string(i) + "]");
  }
  trajectory.Validate("trajectory");
  // A sweep or a torque profile cut short is not the experiment it claims to be.
  if (std::isfinite(trajectory.EndTime()) &&
      duration_s < trajectory.EndTime() - 0.5 * servo_period_s) {
    throw ValidationError("duration_s", "duration_s = " + FormatValue(duration_s) +
                                            " must be >= the velocity sweep's duration " +
                                            FormatValue(trajectory.EndTime()) + " s");
  }
  if (lanes.empty()) throw ValidationError("lanes", "lanes must list at least one lane");
  std::set<std::string> names;
  for (std::size_t i = 0; i < lanes.size(); ++i) {
    const std::string key = "lanes[" + std::to_string(i) + "]";
    if (lanes[i].name.empty()) {
      throw ValidationError(key + ".name", key + ".name must not be empty");
    }
    const TorqueProfileParams* profile = lanes[i].compensator.Find<TorqueProfileCompensator>();
    if (profile != nullptr && duration_s < profile->Duration() - 0.5 * servo_period_s) {
      throw ValidationError("duration_s", "duration_s = " + FormatValue(duration_s) +
                                              " must be >= " + key + "'s torque profile duration " +
                                              FormatValue(profile->Duration()) + " s");
    }
    // The name becomes <out>/<name>.csv and a DDS partition: keep it a plain file name.
    const std::string& lane_name = lanes[i].name;
    const bool plain = lane_name.find_first_not_of(
                           "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                           "0123456789._-") == std::string::npos;
    if (!plain || lane_name == "." || lane_name == "..") {
      throw ValidationError(key + ".name", key + ".name = " + lane_name +
                                               " must be a file name (letters, digits, . _ -)");
    }
    if (!names.insert(lane_name).second) {
      throw ValidationError(key + ".name",
                            key + ".name = " + lanes[i].name + " must be unique among lanes");
    }
    lanes[i].compensator.Validate(key + ".compensator");
    lanes[i].joint.Validate(key + ".joint");
    lanes[i].trajectory.Validate(key + ".trajectory");
    const double end_s = lanes[i].trajectory.EndTime();
    if (std::isfinite(end_s) && duration_s < end_s - 0.5 * servo_period_s) {
      throw ValidationError("duration_s", "duration_s = " + FormatValue(duration_s) +
                                              " must be >= " + key + "'s velocity sweep duration " +
                                              FormatValue(end_s) + " s");
    }
  }
}

double ScenarioParams::SteadyStateFrom() const {
  if (!std::isnan(steady_state_from_s)) return steady_state_from_s;
  if (lanes.empty()) return trajectory.SettlingTime();
  double from_s = 0.0;
  for (const LaneSpec& lane : lanes) from_s = std::max(from_s, lane.trajectory.SettlingTime());
  return from_s;
}

std::uint64_t ScenarioParams::Cycles() const {
  return static_cast<std::uint64_t>(std::llround(duration_s / servo_period_s));
}

LaneResult RunLane(const ScenarioParams& scenario, const LaneSpec& lane,
                   const RunOptions& options) {
  JointPlant plant(lane.joint, scenario.load, scenario.drift, scenario.seed);
  const Trajectory trajectory(lane.trajectory);
  std::unique_ptr<Compensator> compensator = MakeCompensator(lane.compensator);
  const double ts = scenario.servo_period_s;
  MetricsAccumulator metrics(scenario.SteadyStateFrom(), ts);

  const std::uint64_t cycles = scenario.Cycles();
  LaneSample sample;
  for (std::uint64_t k = 0; k < cycles; ++k) {
    const double t = static_cast<double>(k) * ts;
    ControlInput input;
    input.desired = trajectory.At(t);
    input.measured_position_rad = plant.MeasurePosition();
    const PlantState before = plant.state();
    // In process every command is applied; the plant says whether it clipped.
    input.previous.saturated = before.torque_saturated;

    double step_ns = std::numeric_limits<double>::quiet_NaN();
    ControlOutput out;
    if (options.clock != nullptr) {
      const std::int64_t start = options.clock();
      out = compensator->Update(input, ts);
      step_ns = static_cast<double>(options.clock() - start);
    } else {
      out = compensator->Update(input, ts);
    }
    plant.Step(out.torque_nm, ts);
    const PlantState& after = plant.state();

    const double error = input.desired.position_rad - before.position_rad;
    metrics.Add(t, error, out.torque_nm, out.weight_norm, step_ns, after.torque_saturated);
    if (options.on_sample) {
      sample.cycle = k;
      sample.time_s = t;
      sample.desired = input.desired;
      sample.position_rad = before.position_rad;
      sample.measured_position_rad = input.measured_position_rad;
      sample.velocity_rad_s = before.velocity_rad_s;
      sample.tracking_error_rad = error;
      sample.filtered_error_rad_s = out.filtered_error_rad_s;
      sample.commanded_torque_nm = out.torque_nm;
      sample.applied_torque_nm = after.applied_torque_nm;
      sample.friction_nm = before.friction_nm;
      sample.friction_estimate_nm = out.friction_estimate_nm;
      sample.load_torque_nm = before.load_torque_nm;
      sample.bristle_state_rad = before.bristle_state_rad;
      sample.weight_norm = out.weight_norm;
      options.on_sample(sample);
    }
  }
  metrics.set_rejected_inputs(compensator->rejected_inputs());
  LaneResult result;
  result.name = lane.name;
  result.compensator = compensator->type();
  result.metrics = metrics.Result();
  return result;
}

}  // namespace stiction::core
