#include "stiction/identification/tune.h"

#include <nlopt.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <stdexcept>

#include "stiction/core/errors.h"
#include "stiction/core/model_compensator.h"
#include "stiction/core/number_text.h"
#include "stiction/core/srwnn.h"
#include "stiction/core/validate.h"

namespace stiction::identification {

namespace {

constexpr double kTwoPi = 6.283185307179586;

// Spectral radius of the linear discrete loop of DiscreteGainMargin with kv
// multiplied by `factor`. State x = [θ, Ts·θ̇, θ(k−1), ė(k−1), u(k−1) … u(k−d)],
// regulation to θd = 0 (e = −θ); u(k) is the torque computed in period k and
// u(k−d) the one applied (d = command_delay_periods; d = 0: u(k) itself).
double LoopSpectralRadius(const core::FeedbackParams& feedback, double inertia_kg_m2,
                          double servo_period_s, int command_delay_periods, double factor) {
  const double ts = servo_period_s;
  const int d = command_delay_periods;
  const int n = 4 + d;
  const double alpha = feedback.error_rate_filter_hz > 0.0
                           ? 1.0 - std::exp(-kTwoPi * feedback.error_rate_filter_hz * ts)
                           : 1.0;
  const double kv = factor * feedback.kv_nm_s_rad;
  // ė(k) = α·(e(k) − e(k−1))/Ts + (1 − α)·ė(k−1), e = −θ.
  Eigen::RowVectorXd rate = Eigen::RowVectorXd::Zero(n);
  rate.head<4>() << -alpha / ts, 0.0, alpha / ts, 1.0 - alpha;
  // u(k) = kv·(ė(k) + Λ·e(k)).
  Eigen::RowVectorXd proportional = Eigen::RowVectorXd::Zero(n);
  proportional(0) = -feedback.lambda_per_s;
  const Eigen::RowVectorXd torque = kv * (rate + proportional);
  // The torque applied this period, as a row on x.
  Eigen::RowVectorXd applied = torque;
  if (d > 0) {
    applied.setZero();
    applied(4 + d - 1) = 1.0;
  }
  const double b = ts * ts / inertia_kg_m2;  // Ts²/M: what τ does to Ts·θ̇ per period
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n);
  a.row(0) = 0.5 * b * applied;
  a(0, 0) += 1.0;
  a(0, 1) += 1.0;
  a.row(1) = b * applied;
  a(1, 1) += 1.0;
  a(2, 0) = 1.0;
  a.row(3) = rate;
  if (d > 0) {
    a.row(4) = torque;  // u(k) becomes u((k+1)−1)
    for (int j = 1; j < d; ++j) a(4 + j, 4 + j - 1) = 1.0;
  }
  if (d == 0) {  // the fixed-size solver: the margins tuned files were written with
    const Eigen::Matrix4d a4 = a;
    return Eigen::EigenSolver<Eigen::Matrix4d>(a4, false).eigenvalues().cwiseAbs().maxCoeff();
  }
  return Eigen::EigenSolver<Eigen::MatrixXd>(a, false).eigenvalues().cwiseAbs().maxCoeff();
}

// The rigid double integrator keeps a root at z = 1 when Λ = 0 (position is
// not fed back): marginal, not unstable. Anything beyond is instability.
bool LoopStable(const core::FeedbackParams& feedback, double inertia_kg_m2, double servo_period_s,
                int command_delay_periods, double factor) {
  return LoopSpectralRadius(feedback, inertia_kg_m2, servo_period_s, command_delay_periods,
                            factor) <= 1.0 + 1e-9;
}

double RoundSignificant(double value, int digits) {
  if (value == 0.0 || !std::isfinite(value)) return value;
  return std::strtod(core::Significant(value, digits).c_str(), nullptr);
}

// The field behind a gain's key in a compensator's parameters (null: not one).
double* FeedbackField(core::FeedbackParams& f, const std::string& key) {
  if (key == "feedback.lambda_per_s") return &f.lambda_per_s;
  if (key == "feedback.kv_nm_s_rad") return &f.kv_nm_s_rad;
  if (key == "feedback.error_rate_filter_hz") return &f.error_rate_filter_hz;
  return nullptr;
}

double* SrwnnField(core::SrwnnParams& p, const std::string& key) {
  if (double* field = FeedbackField(p.feedback, key)) return field;
  if (key == "adaptation.learning_rate") return &p.adaptation.learning_rate;
  if (key == "robust.gain_nm") return &p.robust.gain_nm;
  if (key == "robust.boundary_layer_rad_s") return &p.robust.boundary_layer_rad_s;
  return nullptr;
}

double* Field(core::FeedbackParams& p, const std::string& key) { return FeedbackField(p, key); }
double* Field(core::ModelCompensatorParams& p, const std::string& key) {
  return FeedbackField(p.feedback, key);
}
double* Field(core::SrwnnParams& p, const std::string& key) { return SrwnnField(p, key); }

template <class C>
core::CompensatorParams Apply(const core::CompensatorParams& base,
                              const std::vector<TunedGain>& gains,
                              const std::vector<double>& values) {
  typename C::Params p = base.Get<C>();
  for (std::size_t i = 0; i < gains.size(); ++i) {
    double* field = Field(p, gains[i].key);
    if (field == nullptr) throw std::logic_error("no gain " + gains[i].key);
    *field = values[i];
  }
  return core::CompensatorParams::Of<C>(p);
}

// The compensator `base` with `values` for `gains`.
core::CompensatorParams WithGains(const core::CompensatorParams& base,
                                  const std::vector<TunedGain>& gains,
                                  const std::vector<double>& values) {
  if (base.Find<core::PdCompensator>()) return Apply<core::PdCompensator>(base, gains, values);
  if (base.Find<core::SrwnnCompensator>())
    return Apply<core::SrwnnCompensator>(base, gains, values);
  if (base.Find<core::ModelCompensator>())
    return Apply<core::ModelCompensator>(base, gains, values);
  throw std::logic_error("compensator '" + base.type + "' has no tunable gains");
}

const core::FeedbackParams* FeedbackOf(const core::CompensatorParams& c) {
  if (const auto* p = c.Find<core::PdCompensator>()) return p;
  if (const auto* p = c.Find<core::SrwnnCompensator>()) return &p->feedback;
  if (const auto* p = c.Find<core::ModelCompensator>()) return &p->feedback;
  return nullptr;
}

double ToUnit(const TunedGain& g, double value) {
  const double clamped = std::clamp(value, g.lower, g.upper);
  return g.log_scale ? std::log(clamped / g.lower) / std::log(g.upper / g.lower)
                     : (clamped - g.lower) / (g.upper - g.lower);
}

double FromUnit(const TunedGain& g, double u) {
  const double unit = std::clamp(u, 0.0, 1.0);
  return g.log_scale ? g.lower * std::pow(g.upper / g.lower, unit)
                     : g.lower + unit * (g.upper - g.lower);
}

// Relative slack on the margin constraint: kv is rounded to 6 digits.
constexpr double kMarginTolerance = 1e-5;

constexpr const char* kKvKey = "feedback.kv_nm_s_rad";

// The largest kv that keeps the discrete gain margin ≥ min_margin with the
// other feedback gains of `values` (Λ, the ė filter): the margin is a factor
// on kv, so kv_edge = DiscreteGainMargin at kv = 1.
double MarginKvLimit(const core::FeedbackParams& lane, const std::vector<TunedGain>& gains,
                     const std::vector<double>& values, double inertia_kg_m2, double servo_period_s,
                     int command_delay_periods, double min_margin) {
  core::FeedbackParams f = lane;
  for (std::size_t i = 0; i < gains.size(); ++i) {
    if (gains[i].key == kKvKey) continue;
    if (double* field = FeedbackField(f, gains[i].key)) *field = values[i];
  }
  f.kv_nm_s_rad = 1.0;
  return DiscreteGainMargin(f, inertia_kg_m2, servo_period_s, command_delay_periods) / min_margin;
}

// A gain's bounds, kv's upper one cut to `kv_limit`.
TunedGain Bounded(const TunedGain& g, double kv_limit) {
  TunedGain bounded = g;
  if (g.key == kKvKey) bounded.upper = std::clamp(kv_limit, g.lower * 1.001, g.upper);
  return bounded;
}

double Figure(const core::LaneMetrics& m, TuneObjective objective) {
  return objective == TuneObjective::kPeakError ? m.peak_error_rad : m.rms_error_rad;
}

// Everything one evaluation needs (the NLopt callback's data).
struct Search {
  const core::ScenarioParams* scenario{nullptr};
  core::LaneSpec lane;
  std::vector<TunedGain> gains;
  TuneOptions options;
  double pd_peak_torque_nm{0.0};
  double pd_objective_rad{0.0};
  std::vector<TuneEvaluation> history;
  int best_feasible{-1};  // index into history
  const std::function<void(const TuneProgress&)>* on_batch{nullptr};
  std::exception_ptr error;

  double KvLimit(const std::vector<double>& values) const {
    return MarginKvLimit(*FeedbackOf(lane.compensator), gains, values, lane.joint.inertia_kg_m2,
                         scenario->servo_period_s, options.command_delay_periods,
                         options.min_gain_margin);
  }

  TuneEvaluation Evaluate(const std::vector<double>& values, int index) {
    TuneEvaluation e;
    e.index = index;
    e.gains = values;
    core::LaneSpec run = lane;
    run.compensator = WithGains(lane.compensator, gains, values);
    e.gain_margin = DiscreteGainMargin(*FeedbackOf(run.compensator), lane.joint.inertia_kg_m2,
                                       scenario->servo_period_s, options.command_delay_periods);
    e.metrics = core::RunLane(*scenario, run).metrics;
    e.objective_rad = Figure(e.metrics, options.objective);
    e.torque_ratio = e.metrics.peak_torque_nm / pd_peak_torque_nm;
    const double violation =
        std::max(0.0, e.torque_ratio / options.max_torque_ratio - 1.0) +
        std::max(0.0, options.min_gain_margin * (1.0 - kMarginTolerance) / e.gain_margin - 1.0);
    const bool finite = std::isfinite(e.objective_rad) && e.objective_rad > 0.0 &&
                        std::isfinite(e.torque_ratio) && std::isfinite(e.gain_margin);
    e.feasible = finite && violation == 0.0;
    e.merit = finite ? std::log10(e.objective_rad / pd_objective_rad) +
                           10.0 * (violation + 10.0 * violation * violation)
                     : 10.0;
    return e;
  }
};

double SearchObjective(unsigned n, const double* x, double* /*gradient*/, void* data) {
  auto* search = static_cast<Search*>(data);
  try {
    std::vector<double> values(n);
    for (unsigned i = 0; i < n; ++i) {
      values[i] = RoundSignificant(FromUnit(search->gains[i], x[i]), 6);
    }
    // kv last: its range ends where the margin would (the margin constraint
    // holds by construction).
    const double kv_limit = search->KvLimit(values);
    for (unsigned i = 0; i < n; ++i) {
      if (search->gains[i].key != kKvKey) continue;
      values[i] = RoundSignificant(FromUnit(Bounded(search->gains[i], kv_limit), x[i]), 6);
    }
    const int index = static_cast<int>(search->history.size()) + 1;
    search->history.push_back(search->Evaluate(values, index));
    const TuneEvaluation& e = search->history.back();
    if (e.feasible &&
        (search->best_feasible < 0 || e.merit < search->history[search->best_feasible].merit)) {
      search->best_feasible = index - 1;
    }
    const int batch = std::max(1, search->options.evaluations_per_batch);
    if (*search->on_batch && (index % batch == 0 || index == search->options.max_evaluations)) {
      TuneProgress progress;
      progress.evaluations = index;
      progress.max_evaluations = search->options.max_evaluations;
      progress.gains = &search->gains;
      progress.best = search->best_feasible < 0 ? nullptr : &search->history[search->best_feasible];
      (*search->on_batch)(progress);
    }
    return e.merit;
  } catch (...) {
    search->error = std::current_exception();
    return std::numeric_limits<double>::infinity();
  }
}

const char* StopReason(nlopt_result result) {
  switch (result) {
    case NLOPT_SUCCESS:
      return "success";
    case NLOPT_STOPVAL_REACHED:
      return "stopval reached";
    case NLOPT_FTOL_REACHED:
      return "ftol reached";
    case NLOPT_XTOL_REACHED:
      return "xtol reached";
    case NLOPT_MAXEVAL_REACHED:
      return "max evaluations reached";
    case NLOPT_MAXTIME_REACHED:
      return "max time reached";
    case NLOPT_ROUNDOFF_LIMITED:
      return "roundoff limited";
    case NLOPT_FORCED_STOP:
      return "forced stop";
    default:
      return "failure";
  }
}

}  // namespace

const char* TuneObjectiveName(TuneObjective objective) {
  return objective == TuneObjective::kPeakError ? "peak" : "rms";
}

double DiscreteGainMargin(const core::FeedbackParams& feedback, double inertia_kg_m2,
                          double servo_period_s, int command_delay_periods) {
  if (command_delay_periods < 0 || command_delay_periods > kMaxCommandDelayPeriods) {
    throw core::ValidationError("command_delay_periods",
                                "command_delay_periods = " + std::to_string(command_delay_periods) +
                                    " must be in 0.." + std::to_string(kMaxCommandDelayPeriods));
  }
  const auto stable_at = [&](double factor) {
    return LoopStable(feedback, inertia_kg_m2, servo_period_s, command_delay_periods, factor);
  };
  if (!stable_at(1.0)) {
    // Unstable as given: the factor (< 1) that would bring it to the edge.
    double stable = 0.0;
    double unstable = 1.0;
    for (int i = 0; i < 60; ++i) {
      const double mid = 0.5 * (stable + unstable);
      (stable_at(mid) ? stable : unstable) = mid;
    }
    return stable;
  }
  double stable = 1.0;
  double unstable = 2.0;
  while (stable_at(unstable)) {
    stable = unstable;
    unstable *= 2.0;
    if (unstable > 1e9) return std::numeric_limits<double>::infinity();
  }
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (stable + unstable);
    (stable_at(mid) ? stable : unstable) = mid;
  }
  return stable;
}

std::vector<TunedGain> TunableGains(const core::CompensatorParams& compensator,
                                    double inertia_kg_m2, double servo_period_s,
                                    double pd_peak_torque_nm) {
  const core::FeedbackParams* feedback = FeedbackOf(compensator);
  if (feedback == nullptr) return {};
  // Λ: validation asks ≥ 0; 0.5 1/s to 1/(10·Ts) (100 1/s at 1 ms): the
  // corner of r = ė + Λe from well below the trajectories' frequencies to a
  // decade below the servo rate, where the sampled loop is still near the
  // continuous one.
  // kv: validation asks > 0; up to 2M/Ts, the discrete edge of the loop at
  // Λ = 0 (DiscreteGainMargin): beyond it no Λ or filter stabilises it. The
  // search cuts it further, point by point, to kv_edge(Λ, f_ė)/min_gain_margin.
  std::vector<TunedGain> gains = {
      {"feedback.lambda_per_s", "Λ", 0.5, 0.1 / servo_period_s, true, feedback->lambda_per_s,
       feedback->lambda_per_s},
      {"feedback.kv_nm_s_rad", "kv", 0.1, 2.0 * inertia_kg_m2 / servo_period_s, true,
       feedback->kv_nm_s_rad, feedback->kv_nm_s_rad},
  };
  if (const auto* srwnn = compensator.Find<core::SrwnnCompensator>()) {
    // The ė filter's cut-off: validation asks ≥ 0 (0 = off); 5 Hz to the
    // Nyquist frequency 1/(2Ts), where α = 1 − exp(−π) = 0.96 is nearly off.
    // An unfiltered lane starts there.
    const double nyquist_hz = 0.5 / servo_period_s;
    const double filter =
        feedback->error_rate_filter_hz > 0.0 ? feedback->error_rate_filter_hz : nyquist_hz;
    gains.push_back({"feedback.error_rate_filter_hz", "f_ė", 5.0, nyquist_hz, true,
                     feedback->error_rate_filter_hz, filter});
    // λ: validation asks ≥ 0; 100–100000 (the paper's 1300 and the shipped 3000 inside).
    gains.push_back({"adaptation.learning_rate", "λ", 100.0, 100000.0, true,
                     srwnn->adaptation.learning_rate, srwnn->adaptation.learning_rate});
    // εN: validation asks ≥ 0; at most half the PD lane's peak torque.
    gains.push_back({"robust.gain_nm", "εN", 0.0, 0.5 * pd_peak_torque_nm, false,
                     srwnn->robust.gain_nm, srwnn->robust.gain_nm});
    // φ: validation asks ≥ 0 (0 = pure sign, which chatters); 1e-3–1 rad/s.
    const double layer =
        srwnn->robust.boundary_layer_rad_s > 0.0 ? srwnn->robust.boundary_layer_rad_s : 0.05;
    gains.push_back({"robust.boundary_layer_rad_s", "φ", 1e-3, 1.0, true,
                     srwnn->robust.boundary_layer_rad_s, layer});
  }
  return gains;
}

namespace {

// The scenario as tuned (seed and duration from the options), after the
// checks of CheckTuneRequest.
core::ScenarioParams TunedScenario(const core::ScenarioParams& scenario_in,
                                   const TuneOptions& options) {
  if (!(options.max_torque_ratio > 0.0) || !std::isfinite(options.max_torque_ratio)) {
    throw core::ValidationError(
        "max_torque_ratio",
        "max_torque_ratio = " + core::FormatValue(options.max_torque_ratio) + " must be > 0");
  }
  if (!(options.min_gain_margin >= 1.0) || !std::isfinite(options.min_gain_margin)) {
    throw core::ValidationError("min_gain_margin",
                                "min_gain_margin = " + core::FormatValue(options.min_gain_margin) +
                                    " must be >= 1 (1: the stability edge)");
  }
  if (options.command_delay_periods < 0 ||
      options.command_delay_periods > kMaxCommandDelayPeriods) {
    throw core::ValidationError(
        "command_delay_periods",
        "command_delay_periods = " + std::to_string(options.command_delay_periods) +
            " must be in 0.." + std::to_string(kMaxCommandDelayPeriods));
  }
  if (options.max_evaluations < 1) {
    throw core::ValidationError(
        "max_evaluations",
        "max_evaluations = " + std::to_string(options.max_evaluations) + " must be >= 1");
  }
  core::ScenarioParams scenario = scenario_in;
  scenario.seed = options.seed;
  const double window = scenario.SteadyStateFrom();
  scenario.steady_state_from_s = window;
  if (options.duration_s != 0.0) {
    if (!(options.duration_s > window) || !std::isfinite(options.duration_s)) {
      throw core::ValidationError("duration_s",
                                  "duration_s = " + core::FormatValue(options.duration_s) +
                                      " s must be longer than the steady-state window's start (" +
                                      core::FormatValue(window) + " s)");
    }
    scenario.duration_s = options.duration_s;
  }
  return scenario;
}

const core::LaneSpec& TunedLane(const core::ScenarioParams& scenario,
                                const std::string& lane_name) {
  const auto lane_it = std::find_if(scenario.lanes.begin(), scenario.lanes.end(),
                                    [&](const core::LaneSpec& l) { return l.name == lane_name; });
  if (lane_it == scenario.lanes.end()) {
    std::string names;
    for (const core::LaneSpec& l : scenario.lanes) names += (names.empty() ? "" : ", ") + l.name;
    throw core::ConfigError("lane '" + lane_name + "' is not in scenario " + scenario.name +
                            " (its lanes: " + names + ")");
  }
  if (FeedbackOf(lane_it->compensator) == nullptr) {
    throw core::ConfigError("lane '" + lane_name + "' (compensator " + lane_it->compensator.type +
                            ") cannot be tuned: stiction tune tunes pd, srwnn and model lanes");
  }
  return *lane_it;
}

// The scenario's first pd lane as configured (not itself tuned).
const core::LaneSpec& PdLane(const core::ScenarioParams& scenario) {
  const auto pd_it =
      std::find_if(scenario.lanes.begin(), scenario.lanes.end(), [](const core::LaneSpec& l) {
        return l.compensator.type == core::PdCompensator::kType && !l.compensator.tuned;
      });
  if (pd_it == scenario.lanes.end()) {
    throw core::ConfigError("scenario " + scenario.name +
                            " has no pd lane (as shipped) for the peak-torque constraint");
  }
  return *pd_it;
}

}  // namespace

void CheckTuneRequest(const core::ScenarioParams& scenario, const std::string& lane_name,
                      const TuneOptions& options) {
  const core::ScenarioParams tuned = TunedScenario(scenario, options);
  TunedLane(tuned, lane_name);
  PdLane(tuned);
}

TuneResult TuneLane(const core::ScenarioParams& scenario_in, const std::string& lane_name,
                    const TuneOptions& options,
                    const std::function<void(const TuneProgress&)>& on_batch) {
  const core::ScenarioParams scenario = TunedScenario(scenario_in, options);
  const core::LaneSpec* lane_it = &TunedLane(scenario, lane_name);
  const core::LaneSpec* pd_it = &PdLane(scenario);

  TuneResult result;
  result.pd_lane = pd_it->name;
  result.pd = core::RunLane(scenario, *pd_it).metrics;
  ++result.simulations;
  result.pd_objective_rad = Figure(result.pd, options.objective);
  if (!(result.pd.peak_torque_nm > 0.0) || !(result.pd_objective_rad > 0.0)) {
    throw std::runtime_error("the pd lane '" + pd_it->name +
                             "' has no torque or no error to compare with");
  }

  Search search;
  search.scenario = &scenario;
  search.lane = *lane_it;
  search.options = options;
  search.pd_peak_torque_nm = result.pd.peak_torque_nm;
  search.pd_objective_rad = result.pd_objective_rad;
  search.on_batch = &on_batch;
  search.gains = TunableGains(lane_it->compensator, lane_it->joint.inertia_kg_m2,
                              scenario.servo_period_s, result.pd.peak_torque_nm);
  result.gains = search.gains;
  const std::size_t n = search.gains.size();

  std::vector<double> shipped(n);
  std::vector<double> x(n);
  for (std::size_t i = 0; i < n; ++i) {
    shipped[i] = search.gains[i].shipped;
    x[i] = ToUnit(search.gains[i], search.gains[i].start);
  }
  {
    std::vector<double> start(n);
    for (std::size_t i = 0; i < n; ++i) start[i] = search.gains[i].start;
    const double kv_limit = search.KvLimit(start);
    for (std::size_t i = 0; i < n; ++i) {
      if (search.gains[i].key == kKvKey) {
        x[i] = ToUnit(Bounded(search.gains[i], kv_limit), search.gains[i].start);
      }
    }
  }
  // The lane as configured (its filter off or its φ = 0 included, as written).
  {
    core::LaneSpec run = search.lane;
    TuneEvaluation e;
    e.metrics = core::RunLane(scenario, run).metrics;
    ++result.simulations;
    e.gains = shipped;
    e.objective_rad = Figure(e.metrics, options.objective);
    e.torque_ratio = e.metrics.peak_torque_nm / result.pd.peak_torque_nm;
    e.gain_margin = DiscreteGainMargin(*FeedbackOf(run.compensator), run.joint.inertia_kg_m2,
                                       scenario.servo_period_s, options.command_delay_periods);
    e.feasible = std::isfinite(e.objective_rad) && e.torque_ratio <= options.max_torque_ratio &&
                 e.gain_margin >= options.min_gain_margin * (1.0 - kMarginTolerance);
    e.merit = std::log10(e.objective_rad / result.pd_objective_rad);
    result.shipped = e;
  }

  nlopt_srand(static_cast<unsigned long>(options.seed));
  nlopt_opt opt = nlopt_create(NLOPT_LN_BOBYQA, static_cast<unsigned>(n));
  if (opt == nullptr) throw std::runtime_error("NLopt could not create a BOBYQA optimiser");
  const std::vector<double> lower(n, 0.0);
  const std::vector<double> upper(n, 1.0);
  nlopt_set_lower_bounds(opt, lower.data());
  nlopt_set_upper_bounds(opt, upper.data());
  nlopt_set_min_objective(opt, SearchObjective, &search);
  nlopt_set_maxeval(opt, options.max_evaluations);
  nlopt_set_xtol_abs1(opt, 1e-4);
  nlopt_set_initial_step1(opt, 0.15);
  double merit = 0.0;
  const nlopt_result status = nlopt_optimize(opt, x.data(), &merit);
  nlopt_destroy(opt);
  if (search.error) std::rethrow_exception(search.error);
  result.stop_reason = StopReason(status);
  result.history = search.history;
  result.simulations += static_cast<int>(search.history.size());

  if (search.best_feasible < 0 && !result.shipped.feasible) {
    throw std::runtime_error("no gains found that meet both constraints in " +
                             std::to_string(search.history.size()) +
                             " simulations (raise --max-evaluations, or relax "
                             "--max-torque-ratio / --min-gain-margin)");
  }
  const bool keep_shipped = search.best_feasible < 0 ||
                            (result.shipped.feasible &&
                             result.shipped.merit <= search.history[search.best_feasible].merit);
  result.best = keep_shipped ? result.shipped : search.history[search.best_feasible];
  result.tuned = WithGains(lane_it->compensator, search.gains, result.best.gains);
  result.tuned.tuned = core::TunedMark{"stiction tune", TuneObjectiveName(options.objective),
                                       result.best.objective_rad};
  return result;
}

}  // namespace stiction::identification
