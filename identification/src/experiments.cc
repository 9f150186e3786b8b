#include "stiction/identification/experiments.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "stiction/core/validate.h"

namespace stiction::identification {

namespace {

core::ScenarioParams BaseScenario(const core::JointParams& joint, double servo_period_s,
                                  double duration_s, std::uint64_t seed,
                                  const core::CompensatorParams& compensator,
                                  const core::TrajectoryParams& trajectory) {
  core::ScenarioParams s;
  s.name = "identification";
  s.servo_period_s = servo_period_s;
  // A whole number of servo periods, at least the experiment's length.
  s.duration_s = std::ceil(duration_s / servo_period_s - 1e-9) * servo_period_s;
  s.steady_state_from_s = 0.0;
  s.seed = seed;
  s.joint = joint;
  s.trajectory = trajectory;
  core::LaneSpec lane;
  lane.name = "excite";
  lane.compensator = compensator;
  s.lanes.push_back(lane);
  core::InheritScenarioJointAndTrajectory(s);
  s.Validate();
  return s;
}

}  // namespace

core::FeedbackParams SweepLoopForInertia(const core::FeedbackParams& loop,
                                         double designed_inertia_kg_m2, double inertia_kg_m2) {
  core::RequirePositive("designed_inertia_kg_m2", designed_inertia_kg_m2);
  core::RequirePositive("inertia_kg_m2", inertia_kg_m2);
  if (inertia_kg_m2 == designed_inertia_kg_m2) return loop;
  char text[32];
  std::snprintf(text, sizeof text, "%.4g",
                loop.kv_nm_s_rad * (inertia_kg_m2 / designed_inertia_kg_m2));
  core::FeedbackParams sized = loop;
  sized.kv_nm_s_rad = std::strtod(text, nullptr);
  return sized;
}

core::ScenarioParams VelocitySweepScenario(const core::JointParams& joint,
                                           const VelocitySweepParams& params, std::uint64_t seed) {
  core::TrajectoryParams sweep;
  sweep.type = core::TrajectoryType::kVelocitySweep;
  sweep.sweep = params.profile;
  sweep.Validate("velocity_sweep");
  const auto pd = core::CompensatorParams::Of<core::PdCompensator>(params.feedback);
  return BaseScenario(joint, params.servo_period_s, params.profile.Duration(), seed, pd, sweep);
}

core::ScenarioParams PreslidingScenario(const core::JointParams& joint,
                                        const PreslidingParams& params, std::uint64_t seed) {
  core::TrajectoryParams rest;  // θd ≡ 0
  rest.type = core::TrajectoryType::kSine;
  rest.amplitude_rad = 0.0;
  const auto profile = core::CompensatorParams::Of<core::TorqueProfileCompensator>(params.profile);
  profile.Validate("presliding");
  return BaseScenario(joint, params.servo_period_s, params.profile.Duration(), seed, profile, rest);
}

core::ScenarioParams TrajectoryExperimentScenario(const core::JointParams& joint,
                                                  const TrajectoryExperimentParams& params,
                                                  std::uint64_t seed) {
  const auto pd = core::CompensatorParams::Of<core::PdCompensator>(params.feedback);
  return BaseScenario(joint, params.servo_period_s, params.duration_s, seed, pd, params.trajectory);
}

std::string ExperimentName(const core::ScenarioParams& scenario) {
  if (scenario.trajectory.type == core::TrajectoryType::kVelocitySweep) return "velocity-sweep";
  if (!scenario.lanes.empty() &&
      scenario.lanes.front().compensator.Find<core::TorqueProfileCompensator>() != nullptr) {
    return "presliding";
  }
  return "trajectory";
}

ExperimentSummary RunExperiment(const core::ScenarioParams& scenario, const SampleSink& sink) {
  core::RunOptions run;
  run.on_sample = sink;
  core::RunLane(scenario, scenario.lanes.front(), run);
  ExperimentSummary summary;
  summary.name = ExperimentName(scenario);
  summary.runs = scenario.trajectory.type == core::TrajectoryType::kVelocitySweep
                     ? scenario.trajectory.sweep.Speeds().size()
                     : 1;
  summary.samples = scenario.Cycles();
  summary.duration_s = static_cast<double>(summary.samples) * scenario.servo_period_s;
  return summary;
}

ExperimentSummary RunVelocitySweep(const core::JointParams& joint,
                                   const VelocitySweepParams& params, std::uint64_t seed,
                                   const SampleSink& sink) {
  return RunExperiment(VelocitySweepScenario(joint, params, seed), sink);
}

ExperimentSummary RunPresliding(const core::JointParams& joint, const PreslidingParams& params,
                                std::uint64_t seed, const SampleSink& sink) {
  return RunExperiment(PreslidingScenario(joint, params, seed), sink);
}

ExperimentSummary RunTrajectoryExperiment(const core::JointParams& joint,
                                          const TrajectoryExperimentParams& params,
                                          std::uint64_t seed, const SampleSink& sink) {
  return RunExperiment(TrajectoryExperimentScenario(joint, params, seed), sink);
}

}  // namespace stiction::identification
