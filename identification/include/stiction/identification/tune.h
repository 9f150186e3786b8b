#pragma once

// `stiction tune`: a lane's gains tuned by closed-loop simulation of the
// scenario's (twin) joint, with NLopt's BOBYQA (derivative-free, bounded).

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "stiction/core/compensator.h"
#include "stiction/core/scenario.h"

namespace stiction::identification {

/// The tracking-error figure minimised, over the scenario's steady-state window.
enum class TuneObjective { kPeakError, kRmsError };
/// "peak" | "rms" (the --objective names and the tuned file's `objective:`).
const char* TuneObjectiveName(TuneObjective objective);

/// One gain the search moves, by its key in the compensator file.
struct TunedGain {
  std::string key;     // "feedback.kv_nm_s_rad", "adaptation.learning_rate", ...
  std::string symbol;  // as a control engineer writes it: "kv", "Λ", "λ", ...
  double lower{0.0};   // bounds: the config validation's range cut to a sane physical one
  double upper{0.0};
  bool log_scale{false};  // searched in log(value) (gains spanning decades)
  double shipped{0.0};    // the lane's value as configured
  double start{0.0};      // where the search starts: `shipped`, or in the bounds if it is not
};

/// The longest command delay DiscreteGainMargin models, in servo periods.
inline constexpr int kMaxCommandDelayPeriods = 10;

/// The discrete loop margin at the servo period: the factor by which kv can
/// be multiplied before the loop τ = kv·(ė + Λe) on the rigid inertia
/// M θ̈ = τ loses stability, with everything the compensator does between
/// the encoder and the torque: ė the backward difference of e (low-passed
/// with the first-order filter if error_rate_filter_hz > 0, as FilteredError
/// does), τ held over the period (zero-order hold), and applied
/// `command_delay_periods` periods after the state it answers (0: in the
/// period itself, the in-process and lockstep timing; 1: a period later, a
/// real-time answer that missed its window, or a loop over topics with no
/// answer window such as the ROS 2 interface). Friction, which only adds
/// damping, and the adaptive or model terms are left out. Computed from the
/// eigenvalues of the (4 + d)-state discrete loop (θ, Ts·θ̇, θ(k−1), filtered
/// ė, the d torques in flight) by bisection on the factor. With Λ = 0, no
/// filter and no delay the characteristic polynomial is
/// z² − (1 − a/2)z + a/2, a = kv·Ts/M, so the edge is a = 2 exactly
/// (det = a/2 = 1): the margin is then 2M/(kv·Ts). A delay d multiplies the
/// loop term by z^−d: (z − 1)·z^(d+1) + (a/2)(z + 1) = 0 after the marginal
/// root z = 1 is taken out; one period of delay moves the edge from a = 2 to
/// a = 2(√2 − 1) = 0.83 (Schur–Cohn on the cubic). Throws core::ValidationError keyed
/// "command_delay_periods" outside 0..kMaxCommandDelayPeriods.
double DiscreteGainMargin(const core::FeedbackParams& feedback, double inertia_kg_m2,
                          double servo_period_s, int command_delay_periods = 0);

struct TuneOptions {
  TuneObjective objective{TuneObjective::kPeakError};
  /// Peak torque ≤ max_torque_ratio × the pd lane's (as shipped), > 0.
  double max_torque_ratio{1.5};
  /// DiscreteGainMargin ≥ this, ≥ 1 (1: up to the stability edge).
  double min_gain_margin{2.0};
  /// The margin's command delay (DiscreteGainMargin), 0..kMaxCommandDelayPeriods:
  /// 0 for the in-process and lockstep timing the search simulates, 1 for a
  /// lane deployed over the ROS 2 interface or in real time on a loaded host.
  int command_delay_periods{0};
  int max_evaluations{120};       // closed-loop simulations of the search, ≥ 1
  int evaluations_per_batch{10};  // on_batch is called after each this many
  /// Seeds NLopt's random numbers (nlopt_srand; BOBYQA itself draws none) and
  /// replaces the scenario's seed, i.e. the joint's noise realisation tuned on.
  std::uint64_t seed{1};
  /// Shortens the simulated run to this many seconds (> the steady-state
  /// window's start); 0: the scenario's duration_s.
  double duration_s{0.0};
};

/// One closed-loop simulation of the search.
struct TuneEvaluation {
  int index{0};               // 1-based
  std::vector<double> gains;  // in TuneResult::gains order
  double objective_rad{0.0};  // the chosen error figure
  core::LaneMetrics metrics;
  double torque_ratio{0.0};  // peak torque / the pd lane's
  double gain_margin{0.0};   // DiscreteGainMargin
  bool feasible{false};      // both constraints hold and the figures are finite
  double merit{0.0};         // what the search minimised (see TuneLane)
};

/// Reported after every TuneOptions::evaluations_per_batch simulations.
struct TuneProgress {
  int evaluations{0};
  int max_evaluations{0};
  const TuneEvaluation* best{nullptr};           // the best feasible so far; null if none yet
  const std::vector<TunedGain>* gains{nullptr};  // what best->gains are
};

struct TuneResult {
  core::CompensatorParams tuned;  // the lane's compensator with the tuned gains, marked tuned
  std::vector<TunedGain> gains;
  TuneEvaluation shipped;  // the lane as configured
  TuneEvaluation best;     // the tuned gains (exactly the values in `tuned`)
  core::LaneMetrics pd;    // the pd lane as shipped: the torque reference
  std::string pd_lane;
  double pd_objective_rad{0.0};
  int simulations{0};  // all closed-loop runs: the pd lane, the shipped lane, the search
  std::vector<TuneEvaluation> history;  // every simulation of the search, in order
  std::string stop_reason;              // NLopt's
};

/// The gains a compensator of this kind exposes to `stiction tune`, with
/// bounds for a joint of inertia M and servo period Ts: for pd Λ and kv; for
/// model Λ and kv; for srwnn Λ, kv, the ė filter, λ, the robust gain εN
/// (≤ pd_peak_torque_nm / 2) and its boundary layer φ. Empty for a kind that
/// cannot be tuned.
std::vector<TunedGain> TunableGains(const core::CompensatorParams& compensator,
                                    double inertia_kg_m2, double servo_period_s,
                                    double pd_peak_torque_nm);

/// The bad-input checks of TuneLane, without simulating: ConfigError (one
/// line) for an unknown lane, a lane that cannot be tuned, a scenario without
/// a pd lane; core::ValidationError whose key() is the field of TuneOptions
/// ("max_torque_ratio", ...) for options out of range.
void CheckTuneRequest(const core::ScenarioParams& scenario, const std::string& lane_name,
                      const TuneOptions& options);

/// Tunes lane `lane_name` of `scenario` (already loaded): BOBYQA on the gains
/// of TunableGains, each mapped to [0, 1] (linearly, or in log for a
/// log_scale gain), starting from the lane's values, each point rounded to
/// 6 significant digits before it is simulated (so the written file is what
/// was simulated). Merit = log10(objective / the pd lane's objective) +
/// 10·(v + 10·v²), v the summed relative violations of the torque and margin
/// constraints; a non-finite run scores 10. The result is the best feasible
/// point, the lane as configured if that is better. Deterministic for a
/// scenario and options. ConfigError (one line) for an unknown lane, a lane
/// that cannot be tuned, a scenario without a pd lane, or options out of
/// range; std::runtime_error if no feasible point was found.
TuneResult TuneLane(const core::ScenarioParams& scenario, const std::string& lane_name,
                    const TuneOptions& options,
                    const std::function<void(const TuneProgress&)>& on_batch = {});

}  // namespace stiction::identification
