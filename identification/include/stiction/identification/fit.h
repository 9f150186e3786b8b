#pragma once

// Offline friction fits with Ceres: static models to the velocity-sweep map,
// LuGre in two stages (static part from the sweep, σ0, σ1 and M from the
// simulation error of presliding or trajectory runs).

#include <cstddef>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "stiction/core/friction.h"
#include "stiction/core/joint_dynamics.h"
#include "stiction/identification/recording.h"

namespace stiction::identification {

/// What a recording is, judged from its setpoint columns:
///  - presliding:     θd, θ̇d, θ̈d all zero (open-loop torque, no setpoint);
///  - velocity sweep: at least 3 constant-velocity plateaus (θ̈d = 0, θ̇d ≠ 0
///                    constant over ≥ min_plateau_samples) covering ≥ half
///                    the rows;
///  - trajectory:     anything else.
enum class RecordingKind { kVelocitySweep, kPresliding, kTrajectory };
const char* RecordingKindName(RecordingKind kind);

/// One steady-state point of the sweep map.
struct SweepPoint {
  double velocity_rad_s{0.0};   // the plateau's θ̇d
  double mean_torque_nm{0.0};   // mean applied torque over the settled part
  double torque_std_nm{0.0};    // its sample standard deviation
  std::size_t samples{0};       // in the settled part
  std::size_t first_sample{0};  // index of the settled part's first sample
  /// RMS deviation of the encoder reading from a straight line over the
  /// settled part [rad], and the white-noise level of the reading estimated
  /// from its first differences [rad].
  double line_deviation_rad{0.0};
  double reading_noise_rad{0.0};
  /// Steady sliding: line_deviation ≤ 3·reading_noise + 1e-9 rad. Otherwise
  /// the joint stick-slips on this plateau (the mean torque is then not the
  /// steady-state friction at θ̇d) and the fits leave the point out.
  bool steady{true};
  /// Means of θm and sin θm over the settled part (the spring and gravity
  /// torques of the plateau's balance) [rad], [-].
  double mean_position_rad{0.0};
  double mean_sin_position{0.0};
  /// The friction's share of the mean torque, |τ̄(v) − τ̄(−v)|/2 with the
  /// plateau at −v (|τ̄| without one); set by FitFriction [N·m].
  double friction_share_nm{0.0};
};

/// Plateaus of constant nonzero θ̇d with θ̈d = 0, at least min_samples long;
/// the settled part is the last settled_fraction of each.
std::vector<SweepPoint> ExtractSweepPoints(const Recording& recording,
                                           double settled_fraction = 0.5,
                                           std::size_t min_samples = 200);
RecordingKind ClassifyRecording(const Recording& recording, std::size_t min_plateau_samples = 200);

/// Progress of a running fit, once per Ceres iteration.
struct FitProgress {
  std::string stage;  // "static" or "dynamic"
  int iteration{0};
  double cost{0.0};
  double gradient_max_norm{0.0};
  double step_norm{0.0};
};

struct FitOptions {
  core::FrictionModelType model{core::FrictionModelType::kLuGre};
  /// Huber loss on the sweep residuals with this scale [N·m]; 0 = plain
  /// least squares.
  double huber_scale_nm{0.0};
  int max_iterations{200};
  double settled_fraction{0.5};
  std::size_t min_plateau_samples{200};
  /// Implicit sub-steps n per sample in the simulation-error fit; 0 (the
  /// default): chosen for the data's rate, the fewest that keep a sub-step no
  /// longer than max_substep_s at the median sample period (1 kHz: 20, with
  /// the extrapolation's second copy at 40; 2 kHz: 10; 20 kHz and up: 1).
  /// 50 µs with the extrapolation below: on the nominal joint (data at 200
  /// sub-steps, 2^20 counts/rev encoder with 2 µrad noise) doubling n from
  /// there moves no estimate by more than 0.4 standard errors
  /// (FitContinuousTime.RefiningTheIntegrationMovesNoEstimateBeyondItsError).
  int simulation_substeps{0};
  double max_substep_s{5e-5};
  /// Simulate each run twice, in n and 2n sub-steps per sample, and fit the
  /// Richardson extrapolation 2·θ(2n) − θ(n) (LuGreSimulationResidual): the
  /// implicit sub-step's O(h) numerical damping cancels, so the estimates are
  /// the continuous-time parameters to O(h²) (a real joint is continuous).
  bool richardson_extrapolation{true};
  /// The simulation residual's unit [rad] (conditions the cost).
  double position_scale_rad{1e-6};
  /// Known inertia M [kg·m²]: held fixed in the dynamic stage. Unset: M is
  /// fitted, starting from initial_inertia_kg_m2.
  std::optional<double> known_inertia_kg_m2;
  double initial_inertia_kg_m2{0.01};
  /// The joint's terms outside friction (core::JointParams), fitted in the
  /// static stage from the plateaus' balance
  ///   τ̄ = F(v) + C·v + K·mean θ + G·mean sin θ + L
  /// and held in the dynamic stage's simulation. Given: held at that value;
  /// unset: fitted. K and G separate because the sweep's fast plateaus travel
  /// up to 1.5 rad (sin θ departs from θ), L because each plateau is run in
  /// both directions over the same positions (the even part of the map).
  std::optional<double> known_stiffness_nm_rad;
  std::optional<double> known_gravity_nm;
  std::optional<double> known_load_nm;
  /// A fitted K, G or L whose largest torque over the sweep's positions is
  /// below this fraction of Fc, or within 3 standard errors of 0, is held at
  /// 0 (stage "negligible") and the map refitted: it changes nothing the
  /// data shows, and a trajectory's prediction-error fit is upset by any
  /// torque its simulation has and the record does not (see FitFriction).
  double negligible_joint_torque_fraction{0.01};
  /// Viscous C is always given (default 0), never fitted: C·θ̇ and σ2·θ̇
  /// are the same torque in every experiment (core::JointServoPeriod solves
  /// for θ̇ with both in it), so no data separates them. With C = 0 the
  /// estimate of σ2 is the joint's total viscous damping σ2 + C, and the
  /// report says so; with the true C given, σ2 is the friction's own.
  double viscous_nm_s_rad{0.0};
  /// Sweep plateaus slower than this factor × the speed where the measured
  /// map peaks are left out (stick-slip/dither bias fades above the peak).
  double sweep_speed_margin{2.0};
  /// LuGre: fit Fs in the dynamic stage (from the break-away behaviour of the
  /// presliding/trajectory runs, which an open-loop ramp shows without the
  /// loop's dither) rather than take the sweep's extrapolation to v → 0.
  bool static_level_from_dynamic_data{true};
  /// Trajectory runs (closed-loop, through break-away) enter the dynamic
  /// stage as prediction error through a fixed output-injection observer
  /// (LuGreSimulationResidual); presliding runs as pure simulation error.
  /// One solve per bandwidth [Hz], each started from the previous estimate:
  /// the high first bandwidth converges from the sweep/presliding start
  /// values, the lower ones inject less encoder noise into the simulated
  /// state. The estimate and covariance reported are those of the lowest
  /// bandwidth whose covariance is full rank (on noise-free data the lowest
  /// can be ill-conditioned while exact). 0 = pure simulation error (diverges
  /// at every reversal: see LuGreSimulationResidual).
  std::vector<double> trajectory_observer_hz{100.0, 40.0, 20.0};
  /// Also refine the static parameters in the dynamic stage: all seven
  /// LuGre parameters from the simulation/prediction error, started from the
  /// sweep fit. Needs presliding and trajectory data together (presliding
  /// pins σ0, σ1, M and Fs; the trajectory's sliding shows Fc, vs, σ2). The
  /// sweep alone carries a bias in a noisy loop that no covariance of its
  /// map can show (the loop's velocity dither smooths the Stribeck dip into
  /// another Stribeck curve: vs high, Fs low), which this refinement removes.
  bool refine_static_in_dynamic_stage{false};
  /// Called once per Ceres iteration; returning false aborts the fit (which
  /// then is not usable).
  std::function<bool(const FitProgress&)> on_progress;
  void Validate() const;
};

/// One estimated parameter.
struct ParameterEstimate {
  std::string name;  // the friction key, e.g. "coulomb_nm", or a joint key ("inertia_kg_m2")
  /// "static", "dynamic", "given" (held at a given value), "negligible" (a
  /// joint term held at 0, see FitOptions::negligible_joint_torque_fraction)
  /// or "unidentifiable" (see held())
  std::string stage;
  double estimate{0.0};
  /// From ceres::Covariance, scaled by the residual variance; NaN when the
  /// covariance is rank-deficient ("not identifiable from this data").
  double standard_error{std::numeric_limits<double>::quiet_NaN()};
  bool identifiable{false};
  /// Held at a value, not estimated: "given", "negligible" or
  /// "unidentifiable" (a joint term the sweep map's covariance could not
  /// separate from the friction: held at 0).
  bool held() const {
    return stage == "given" || stage == "negligible" || stage == "unidentifiable";
  }
};

/// One Ceres solve.
struct StageReport {
  std::string name;  // "static" or "dynamic"
  std::string data;  // what it was fitted to
  std::vector<std::string> files;
  std::size_t residuals{0};
  std::size_t parameters{0};  // free parameters
  double residual_rms{0.0};   // in residual_unit
  std::string residual_unit;  // "N·m" or "rad"
  int iterations{0};
  double time_s{0.0};
  std::string termination;    // ceres::TerminationTypeToString
  std::string message;        // Ceres's message
  bool usable{false};         // Summary::IsSolutionUsable()
  bool covariance_ok{false};  // false: rank-deficient
  double aic{0.0};            // n·ln(RSS/n) + 2k
  double bic{0.0};            // n·ln(RSS/n) + k·ln n
};

struct FitResult {
  core::FrictionParams friction;  // valid only when usable
  std::vector<ParameterEstimate> parameters;
  std::vector<StageReport> stages;
  std::vector<std::string> data_files;
  std::size_t sweep_points{0};
  /// Usable: every stage's Summary usable, all parameters finite and within
  /// sane physical ranges and FrictionParams::Validate() passes. When false,
  /// `failure` says why and nothing may be written.
  bool usable{false};
  std::string failure;
  /// Implicit sub-steps per sample the dynamic stage integrated with (0: no
  /// dynamic stage).
  int simulation_substeps{0};
  bool richardson_extrapolation{false};  // and 2n, extrapolated
  const ParameterEstimate* Find(const std::string& name) const;
};

/// The fitted joint outside friction: M (0 when the fit has none), C, K, G
/// and the constant load L, as core::JointServoPeriod takes them.
struct FittedJointTerms {
  core::JointCoefficients<double> joint;
  core::LoadCoefficients<double> load;
};
FittedJointTerms JointTermsOf(const FitResult& result);

/// Fits options.model to the recordings (see RecordingKind): the static
/// models and LuGre's static part to the velocity-sweep points, LuGre's σ0,
/// σ1 (and M) to the simulation error of every presliding and trajectory
/// recording. Throws core::ConfigError when the data cannot determine the
/// model (no sweep plateaus; lugre without presliding or trajectory data) or
/// options are invalid. A failed or absurd fit is not thrown: it comes back
/// with usable = false.
FitResult FitFriction(const std::vector<Recording>& recordings, const FitOptions& options);

/// The fitted.yaml text: `friction:` (read as is by the model compensator,
/// the keys of a joint file's friction section) and `fit:` (metadata:
/// standard errors, residual RMS, iterations, time, termination, AIC/BIC,
/// data files). Throws std::invalid_argument if the result is not usable.
std::string FittedYaml(const FitResult& result);

/// The summary table printed by `stiction fit`.
std::string FitSummaryTable(const FitResult& result);

}  // namespace stiction::identification
