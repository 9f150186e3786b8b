#pragma once

// Identification experiments on the joint as scenarios (pure computation): in
// process each runs the plant with its loop and streams the lane samples,
// which the CLI writes in the lane CSV format; over DDS (`stiction excite
// --transport dds-lockstep`) the same scenario runs as a joint and a
// controller process and the lane CSV is rebuilt from the recorder.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "stiction/core/compensator.h"
#include "stiction/core/joint.h"
#include "stiction/core/scenario.h"
#include "stiction/core/trajectory.h"

namespace stiction::identification {

using SampleSink = std::function<void(const core::LaneSample&)>;

/// Each experiment is a scenario with one lane (named "excite"): what
/// `stiction excite` runs in process or over DDS. The shipped files
/// config/scenarios/identification/*.yaml are these scenarios with the
/// defaults below; the builders here serve tests and benchmarks.

/// Velocity sweep: closed-loop constant-velocity plateaus (trajectory type
/// velocity-sweep, core::VelocitySweepProfile) under a PD-type loop, one
/// continuous run; a fit takes the mean applied torque over the settled part
/// of each plateau.
struct VelocitySweepParams {
  core::VelocitySweepProfile profile;
  double servo_period_s{0.001};
  /// The sweep's loop: a stiff position loop (kv·Λ = 2000 N·m/rad instead of
  /// the paper's 200, so the steady lag F/(kv·Λ) builds in seconds, not
  /// minutes, at 1e-4 rad/s) with a low rate gain kv = 5 (the encoder's
  /// quantisation reaches the torque as kv·ė, and a noisy torque dithers the
  /// LuGre bristles: with kv = 40 the mean torque at 1e-3 rad/s is 60 % low).
  /// Below a few mm/s the joint still stick-slips or dithers; the fit leaves
  /// those plateaus out (see FitFriction).
  core::FeedbackParams feedback{400.0, 5.0, 0.0};
};

/// The sweep's loop sized for another joint's inertia: kv × M / M_designed,
/// Λ kept. The loop with the joint, M θ̈ + kv θ̇ + kv Λ θ = kv (θ̇d + Λ θd),
/// has the poles of s² + (kv/M) s + (kv/M) Λ, so scaling kv with M keeps its
/// bandwidth and damping (the shipped loop, kv = 5 and Λ = 400 for M = 0.02:
/// ωn 316 rad/s, ζ 0.40; on M = 0.6 kg·m² unscaled: ωn 57 rad/s, ζ 0.07,
/// which rings through every plateau). The scaled kv is rounded to 4
/// significant digits (a gain as an engineer writes it, and one that a
/// scenario file carries exactly); equal inertias give `loop` unchanged.
/// Throws core::ValidationError on a non-positive inertia.
core::FeedbackParams SweepLoopForInertia(const core::FeedbackParams& loop,
                                         double designed_inertia_kg_m2, double inertia_kg_m2);

/// Presliding: open-loop torque (compensator torque-profile, θd ≡ 0) from rest.
struct PreslidingParams {
  core::TorqueProfileParams profile;
  double servo_period_s{0.001};
};

/// Trajectory: the paper's sine (or any trajectory, e.g. a multi-sine) under
/// the PD-type loop (Λ = 5, kv = 40), from rest.
struct TrajectoryExperimentParams {
  core::TrajectoryParams trajectory;  // default: 0.05 sin(2πt/6) rad
  double duration_s{30.0};
  double servo_period_s{0.001};
  core::FeedbackParams feedback;  // default Λ = 5, kv = 40
};

/// The scenarios (validated; throw core::ValidationError). No load, no drift.
core::ScenarioParams VelocitySweepScenario(const core::JointParams& joint,
                                           const VelocitySweepParams& params, std::uint64_t seed);
core::ScenarioParams PreslidingScenario(const core::JointParams& joint,
                                        const PreslidingParams& params, std::uint64_t seed);
core::ScenarioParams TrajectoryExperimentScenario(const core::JointParams& joint,
                                                  const TrajectoryExperimentParams& params,
                                                  std::uint64_t seed);

/// "velocity-sweep", "presliding" or "trajectory", judged from the scenario's
/// trajectory and compensator.
std::string ExperimentName(const core::ScenarioParams& scenario);

/// What an experiment produced.
struct ExperimentSummary {
  std::string name;  // "velocity-sweep", "presliding", "trajectory"
  std::size_t runs{0};
  std::size_t samples{0};
  double duration_s{0.0};  // simulated
};

/// Runs the scenario's first lane in process from rest and calls `sink` once
/// per servo cycle.
ExperimentSummary RunExperiment(const core::ScenarioParams& scenario, const SampleSink& sink);

/// RunExperiment of the scenarios above.
ExperimentSummary RunVelocitySweep(const core::JointParams& joint,
                                   const VelocitySweepParams& params, std::uint64_t seed,
                                   const SampleSink& sink);
ExperimentSummary RunPresliding(const core::JointParams& joint, const PreslidingParams& params,
                                std::uint64_t seed, const SampleSink& sink);
ExperimentSummary RunTrajectoryExperiment(const core::JointParams& joint,
                                          const TrajectoryExperimentParams& params,
                                          std::uint64_t seed, const SampleSink& sink);

}  // namespace stiction::identification
