#include "stiction/identification/fit.h"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <memory>

#include "fit_report.h"
#include "stiction/core/errors.h"
#include "stiction/core/validate.h"
#include "stiction/identification/cost_functors.h"

namespace stiction::identification {

namespace {

using core::FrictionModelType;

// The parameter blocks' storage (layout and entry names: cost_functors.h).
// The problems hold pointers into one FitParameters, which outlives them.
using StaticValues = std::array<double, StaticBlock::kSize>;
using DynamicValues = std::array<double, DynamicBlock::kSize>;
using JointValues = std::array<double, JointBlock::kSize>;

struct FitParameters {
  // [ln Fc, ln(Fs − Fc), ln vs, ln σ2]; coulomb-viscous: [ln Fc, ln σ2] first
  StaticValues log_static{};
  DynamicValues log_dynamic{};  // [ln σ0, ln σ1, ln M]
  JointValues joint{};          // [C, K, G, L]
};

// The static block's entries the model uses.
std::size_t StaticBlockSize(FrictionModelType model) {
  return model == FrictionModelType::kCoulombViscous ? StaticBlock::kCoulombViscousSize
                                                     : StaticBlock::kSize;
}

// The joint block's entries, as the joint file names them.
const std::vector<std::string> kJointTermNames = {"viscous_nm_s_rad", "stiffness_nm_rad",
                                                  "gravity_nm", "load_nm"};
// The dynamic block's, natural.
const std::vector<std::string> kDynamicNames = {"sigma0_nm_rad", "sigma1_nm_s_rad",
                                                "inertia_kg_m2"};

class ProgressCallback final : public ceres::IterationCallback {
 public:
  ProgressCallback(std::string stage, const std::function<bool(const FitProgress&)>& callback)
      : stage_(std::move(stage)), callback_(callback) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& summary) override {
    if (!callback_) return ceres::SOLVER_CONTINUE;
    FitProgress progress;
    progress.stage = stage_;
    progress.iteration = summary.iteration;
    progress.cost = summary.cost;
    progress.gradient_max_norm = summary.gradient_max_norm;
    progress.step_norm = summary.step_norm;
    return callback_(progress) ? ceres::SOLVER_CONTINUE : ceres::SOLVER_ABORT;
  }

 private:
  std::string stage_;
  const std::function<bool(const FitProgress&)>& callback_;
};

ceres::Solver::Options SolverOptions(const FitOptions& options, ProgressCallback* callback) {
  ceres::Solver::Options solver;
  solver.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  solver.linear_solver_type = ceres::DENSE_QR;
  solver.max_num_iterations = options.max_iterations;
  solver.function_tolerance = 1e-12;
  solver.gradient_tolerance = 1e-14;
  solver.parameter_tolerance = 1e-12;
  solver.num_threads = 1;
  solver.logging_type = ceres::SILENT;
  solver.minimizer_progress_to_stdout = false;
  solver.callbacks.push_back(callback);
  solver.update_state_every_iteration = false;
  return solver;
}

// One solve, reporting each iteration to options.on_progress as `stage`.
ceres::Solver::Summary SolveProblem(const std::string& stage, const FitOptions& options,
                                    ceres::Problem& problem) {
  ProgressCallback callback(stage, options.on_progress);
  ceres::Solver::Summary summary;
  ceres::Solve(SolverOptions(options, &callback), &problem, &summary);
  return summary;
}

struct Block {
  double* values;
  int size;
};

// Covariance of the free blocks, in the order given, scaled by the residual
// variance s² = RSS/(n − k). Empty when Ceres finds it rank-deficient.
std::optional<Eigen::MatrixXd> Covariance(ceres::Problem& problem, const std::vector<Block>& blocks,
                                          double rss, std::size_t residuals) {
  int k = 0;
  int free = 0;  // held entries (a SubsetManifold) have no degree of freedom
  for (const Block& b : blocks) {
    k += b.size;
    free += problem.ParameterBlockTangentSize(b.values);
  }
  if (residuals <= static_cast<std::size_t>(free)) return std::nullopt;
  ceres::Covariance::Options options;
  options.algorithm_type = ceres::DENSE_SVD;
  options.null_space_rank = 0;  // rank-deficient: fail, never truncate
  options.min_reciprocal_condition_number = 1e-12;
  options.num_threads = 1;
  ceres::Covariance covariance(options);
  std::vector<std::pair<const double*, const double*>> pairs;
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    for (std::size_t j = i; j < blocks.size(); ++j) {
      pairs.emplace_back(blocks[i].values, blocks[j].values);
    }
  }
  if (!covariance.Compute(pairs, &problem)) return std::nullopt;
  Eigen::MatrixXd c(k, k);
  int row = 0;
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    int col = row;
    for (std::size_t j = i; j < blocks.size(); ++j) {
      Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> block(blocks[i].size,
                                                                                   blocks[j].size);
      covariance.GetCovarianceBlock(blocks[i].values, blocks[j].values, block.data());
      c.block(row, col, blocks[i].size, blocks[j].size) = block;
      c.block(col, row, blocks[j].size, blocks[i].size) = block.transpose();
      col += blocks[j].size;
    }
    row += blocks[i].size;
  }
  const double variance = rss / static_cast<double>(residuals - static_cast<std::size_t>(free));
  if (!c.allFinite()) return std::nullopt;
  return c * variance;
}

// RSS without the loss function (AIC/BIC, RMS in the residual's unit).
double ResidualSumOfSquares(ceres::Problem& problem, std::size_t* count) {
  ceres::Problem::EvaluateOptions evaluate;
  evaluate.apply_loss_function = false;
  std::vector<double> residuals;
  double cost = 0.0;
  problem.Evaluate(evaluate, &cost, &residuals, nullptr, nullptr);
  double rss = 0.0;
  for (double r : residuals) rss += r * r;
  *count = residuals.size();
  return rss;
}

void AddEstimates(std::vector<ParameterEstimate>& out, const std::string& stage,
                  const std::vector<std::string>& names, const Eigen::VectorXd& values,
                  const Eigen::MatrixXd& jacobian_natural_by_log,
                  const std::optional<Eigen::MatrixXd>& log_covariance) {
  std::optional<Eigen::MatrixXd> natural;
  if (log_covariance) {
    natural = jacobian_natural_by_log * *log_covariance * jacobian_natural_by_log.transpose();
  }
  for (std::size_t i = 0; i < names.size(); ++i) {
    ParameterEstimate e;
    e.name = names[i];
    e.stage = stage;
    e.estimate = values(static_cast<Eigen::Index>(i));
    if (natural) {
      const double variance =
          (*natural)(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(i));
      e.identifiable = std::isfinite(variance) && variance >= 0.0;
      if (e.identifiable) e.standard_error = std::sqrt(variance);
    }
    out.push_back(e);
  }
}

// The static block's natural parameters, in the order of the estimates, and
// d(natural)/d(block).
struct NaturalStatic {
  std::vector<std::string> names;
  Eigen::VectorXd values;
  Eigen::MatrixXd jacobian;
};

NaturalStatic StaticNatural(FrictionModelType model, const StaticValues& log_static) {
  NaturalStatic natural;
  if (model == FrictionModelType::kCoulombViscous) {
    natural.names = {"coulomb_nm", "sigma2_nm_s_rad"};
    natural.values = Eigen::Vector2d(std::exp(log_static[StaticBlock::kLogCoulomb]),
                                     std::exp(log_static[StaticBlock::kCoulombViscousLogSigma2]));
    natural.jacobian = natural.values.asDiagonal();
    return natural;
  }
  natural.names = {"coulomb_nm", "static_nm", "stribeck_velocity_rad_s", "sigma2_nm_s_rad"};
  const double fc = std::exp(log_static[StaticBlock::kLogCoulomb]);
  const double delta = std::exp(log_static[StaticBlock::kLogStaticExcess]);
  natural.values =
      Eigen::Vector4d(fc, fc + delta, std::exp(log_static[StaticBlock::kLogStribeckVelocity]),
                      std::exp(log_static[StaticBlock::kLogSigma2]));
  // Fc = e^a, Fs = e^a + e^b, vs = e^c, σ2 = e^d.
  natural.jacobian = Eigen::MatrixXd::Zero(4, 4);
  natural.jacobian(0, StaticBlock::kLogCoulomb) = fc;
  natural.jacobian(1, StaticBlock::kLogCoulomb) = fc;
  natural.jacobian(1, StaticBlock::kLogStaticExcess) = delta;
  natural.jacobian(2, StaticBlock::kLogStribeckVelocity) = natural.values(2);
  natural.jacobian(3, StaticBlock::kLogSigma2) = natural.values(3);
  return natural;
}

// Sane physical ranges: outside them a "converged" fit is absurd.
std::string CheckRanges(const std::vector<ParameterEstimate>& estimates) {
  struct Range {
    const char* name;
    double low;
    double high;
  };
  const Range ranges[] = {{"coulomb_nm", 1e-6, 1e4},
                          {"static_nm", 1e-6, 1e4},
                          {"stribeck_velocity_rad_s", 1e-7, 1e3},
                          {"sigma2_nm_s_rad", 0.0, 1e4},
                          {"sigma0_nm_rad", 1e-3, 1e10},
                          {"sigma1_nm_s_rad", 0.0, 1e6},
                          {"inertia_kg_m2", 1e-9, 1e6}};
  for (const ParameterEstimate& e : estimates) {
    if (!std::isfinite(e.estimate))
      return e.name + " = " + core::FormatValue(e.estimate) + " is not finite";
    for (const Range& r : ranges) {
      if (e.name == r.name && !(e.estimate >= r.low && e.estimate <= r.high)) {
        return e.name + " = " + core::FormatValue(e.estimate) + " is outside the sane range [" +
               core::FormatValue(r.low) + ", " + core::FormatValue(r.high) + "]";
      }
    }
  }
  return "";
}

}  // namespace

const char* RecordingKindName(RecordingKind kind) {
  switch (kind) {
    case RecordingKind::kVelocitySweep:
      return "velocity-sweep";
    case RecordingKind::kPresliding:
      return "presliding";
    case RecordingKind::kTrajectory:
      return "trajectory";
  }
  return "unknown";
}

std::vector<SweepPoint> ExtractSweepPoints(const Recording& r, double settled_fraction,
                                           std::size_t min_samples) {
  std::vector<SweepPoint> points;
  const std::size_t n = r.size();
  std::size_t i = 0;
  while (i < n) {
    const double v = r.desired_velocity_rad_s[i];
    if (v == 0.0 || r.desired_acceleration_rad_s2[i] != 0.0) {
      ++i;
      continue;
    }
    std::size_t j = i;
    while (j < n && r.desired_velocity_rad_s[j] == v && r.desired_acceleration_rad_s2[j] == 0.0) {
      ++j;
    }
    const std::size_t length = j - i;
    if (length >= min_samples) {
      const std::size_t settled = std::max<std::size_t>(
          2, static_cast<std::size_t>(std::floor(settled_fraction * static_cast<double>(length))));
      const std::size_t first = j - settled;
      double sum = 0.0;
      for (std::size_t k = first; k < j; ++k) sum += r.applied_torque_nm[k];
      const double mean = sum / static_cast<double>(settled);
      double sq = 0.0;
      for (std::size_t k = first; k < j; ++k) {
        sq += (r.applied_torque_nm[k] - mean) * (r.applied_torque_nm[k] - mean);
      }
      SweepPoint p;
      p.velocity_rad_s = v;
      p.mean_torque_nm = mean;
      p.torque_std_nm = std::sqrt(sq / static_cast<double>(settled - 1));
      p.samples = settled;
      p.first_sample = first;
      // Straight line θm ≈ a + b·t over the settled part, and the noise of θm
      // from its first differences (a constant velocity drops out of them).
      double t_mean = 0.0;
      double x_mean = 0.0;
      for (std::size_t k = first; k < j; ++k) {
        t_mean += r.time_s[k];
        x_mean += r.measured_position_rad[k];
      }
      t_mean /= static_cast<double>(settled);
      x_mean /= static_cast<double>(settled);
      double stt = 0.0;
      double stx = 0.0;
      for (std::size_t k = first; k < j; ++k) {
        stt += (r.time_s[k] - t_mean) * (r.time_s[k] - t_mean);
        stx += (r.time_s[k] - t_mean) * (r.measured_position_rad[k] - x_mean);
      }
      const double slope = stx / stt;
      double deviation_sq = 0.0;
      for (std::size_t k = first; k < j; ++k) {
        const double d = r.measured_position_rad[k] - x_mean - slope * (r.time_s[k] - t_mean);
        deviation_sq += d * d;
      }
      const double mean_step = (r.measured_position_rad[j - 1] - r.measured_position_rad[first]) /
                               static_cast<double>(settled - 1);
      double step_sq = 0.0;
      for (std::size_t k = first + 1; k < j; ++k) {
        const double d = r.measured_position_rad[k] - r.measured_position_rad[k - 1] - mean_step;
        step_sq += d * d;
      }
      double sin_sum = 0.0;
      for (std::size_t k = first; k < j; ++k) sin_sum += std::sin(r.measured_position_rad[k]);
      p.mean_position_rad = x_mean;
      p.mean_sin_position = sin_sum / static_cast<double>(settled);
      p.line_deviation_rad = std::sqrt(deviation_sq / static_cast<double>(settled));
      p.reading_noise_rad = std::sqrt(step_sq / static_cast<double>(settled - 1) / 2.0);
      p.steady = p.line_deviation_rad <= 3.0 * p.reading_noise_rad + 1e-9;
      points.push_back(p);
    }
    i = j;
  }
  return points;
}

RecordingKind ClassifyRecording(const Recording& r, std::size_t min_plateau_samples) {
  bool no_setpoint = true;
  for (std::size_t i = 0; i < r.size() && no_setpoint; ++i) {
    no_setpoint = r.desired_position_rad[i] == 0.0 && r.desired_velocity_rad_s[i] == 0.0 &&
                  r.desired_acceleration_rad_s2[i] == 0.0;
  }
  if (no_setpoint) return RecordingKind::kPresliding;
  const std::vector<SweepPoint> points = ExtractSweepPoints(r, 1.0, min_plateau_samples);
  std::size_t covered = 0;
  for (const SweepPoint& p : points) covered += p.samples;
  if (points.size() >= 3 && 2 * covered >= r.size()) return RecordingKind::kVelocitySweep;
  return RecordingKind::kTrajectory;
}

void FitOptions::Validate() const {
  core::RequireNonNegative("huber_scale_nm", huber_scale_nm);
  if (max_iterations < 0) {
    throw core::ValidationError(
        "max_iterations", "max_iterations = " + std::to_string(max_iterations) + " must be >= 0");
  }
  if (!(settled_fraction > 0.0 && settled_fraction <= 1.0)) {
    throw core::ValidationError(
        "settled_fraction",
        "settled_fraction = " + core::FormatValue(settled_fraction) + " must be in (0, 1]");
  }
  if (simulation_substeps < 0 || simulation_substeps > 1000) {
    throw core::ValidationError("simulation_substeps",
                                "simulation_substeps = " + std::to_string(simulation_substeps) +
                                    " must be in [1, 1000], or 0 (from max_substep_s)");
  }
  core::RequirePositive("max_substep_s", max_substep_s);
  core::RequireNonNegative("negligible_joint_torque_fraction", negligible_joint_torque_fraction);
  core::RequirePositive("position_scale_rad", position_scale_rad);
  if (trajectory_observer_hz.empty()) {
    throw core::ValidationError("trajectory_observer_hz",
                                "trajectory_observer_hz is empty: give at least one bandwidth");
  }
  for (const double hz : trajectory_observer_hz) {
    core::RequireNonNegative("trajectory_observer_hz", hz);
  }
  if (known_inertia_kg_m2) core::RequirePositive("known_inertia_kg_m2", *known_inertia_kg_m2);
  core::RequireNonNegative("viscous_nm_s_rad", viscous_nm_s_rad);
  if (known_stiffness_nm_rad) {
    core::RequireNonNegative("known_stiffness_nm_rad", *known_stiffness_nm_rad);
  }
  if (known_gravity_nm) core::RequireFinite("known_gravity_nm", *known_gravity_nm);
  if (known_load_nm) core::RequireFinite("known_load_nm", *known_load_nm);
  core::RequirePositive("initial_inertia_kg_m2", initial_inertia_kg_m2);
}

const ParameterEstimate* FitResult::Find(const std::string& name) const {
  for (const ParameterEstimate& p : parameters) {
    if (p.name == name) return &p;
  }
  return nullptr;
}

FittedJointTerms JointTermsOf(const FitResult& result) {
  const auto value = [&result](const char* name) {
    const ParameterEstimate* p = result.Find(name);
    return p ? p->estimate : 0.0;
  };
  FittedJointTerms terms;
  terms.joint.inertia = value("inertia_kg_m2");
  terms.joint.viscous = value("viscous_nm_s_rad");
  terms.joint.stiffness = value("stiffness_nm_rad");
  terms.joint.gravity = value("gravity_nm");
  terms.load.constant = value("load_nm");
  return terms;
}

namespace {

// ---- the data ----------------------------------------------------------------

// The recordings by the stage that fits them (see RecordingKind).
struct FitData {
  std::vector<std::string> files;  // every recording's source
  std::vector<SweepPoint> points;  // the sweeps' plateaus, all of them
  std::vector<std::string> sweep_files;
  std::vector<const Recording*> dynamic;  // presliding and trajectory runs
  std::vector<std::string> dynamic_files;
};

FitData SortByKind(const std::vector<Recording>& recordings, const FitOptions& options) {
  FitData data;
  for (const Recording& r : recordings) {
    data.files.push_back(r.source);
    const RecordingKind kind = ClassifyRecording(r, options.min_plateau_samples);
    if (kind == RecordingKind::kVelocitySweep) {
      const std::vector<SweepPoint> p =
          ExtractSweepPoints(r, options.settled_fraction, options.min_plateau_samples);
      data.points.insert(data.points.end(), p.begin(), p.end());
      data.sweep_files.push_back(r.source);
    } else {
      data.dynamic.push_back(&r);
      data.dynamic_files.push_back(r.source);
    }
  }
  return data;
}

bool SlowerThan(const SweepPoint& a, const SweepPoint& b) {
  return std::abs(a.velocity_rad_s) < std::abs(b.velocity_rad_s);
}

// Sets each plateau's friction share: the odd part of the map,
// (τ̄(v) − τ̄(−v))/2 over the pair of plateaus at ±v, which run over the same
// positions, so a load, spring or gravity torque (the even part) drops out of
// it. |τ̄| where a plateau has no partner.
void SetFrictionShares(std::vector<SweepPoint>& points) {
  std::vector<double> friction_share(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    friction_share[i] = std::abs(points[i].mean_torque_nm);
    for (const SweepPoint& q : points) {
      if (q.velocity_rad_s == -points[i].velocity_rad_s) {
        friction_share[i] = std::abs(points[i].mean_torque_nm - q.mean_torque_nm) / 2.0;
        break;
      }
    }
  }
  for (std::size_t i = 0; i < points.size(); ++i) points[i].friction_share_nm = friction_share[i];
}

// The plateaus on which the joint slid steadily, slowest first: per
// direction, the ones faster than the peak of the measured map |τ̄|(|v|)
// (below the peak the mean torque falls again with decreasing speed:
// stick-slip or bristle dither, not the steady-state curve, which is
// non-increasing there), and not flagged as stick-slip by the line test.
std::vector<SweepPoint> SteadyPlateaus(const std::vector<SweepPoint>& points,
                                       double sweep_speed_margin) {
  std::vector<SweepPoint> kept;
  for (const double direction : {1.0, -1.0}) {
    std::vector<SweepPoint> side;
    for (const SweepPoint& p : points) {
      if (p.velocity_rad_s * direction > 0.0) side.push_back(p);
    }
    std::sort(side.begin(), side.end(), SlowerThan);
    // The peak: scanning up from the slowest plateau, the first one faster
    // neighbour of which has a lower |τ̄| (none: a monotone map, keep all).
    std::size_t peak = 0;
    for (std::size_t i = 0; i + 1 < side.size(); ++i) {
      if (side[i + 1].friction_share_nm < side[i].friction_share_nm) {
        peak = i;
        break;
      }
    }
    // A peak at the slowest plateau means the map is monotone: keep it all.
    // Otherwise the bias fades over a range above the peak: keep speeds
    // above sweep_speed_margin × the peak's.
    const double floor_rad_s =
        peak == 0 ? 0.0 : sweep_speed_margin * std::abs(side[peak].velocity_rad_s);
    for (std::size_t i = peak == 0 ? 0 : peak + 1; i < side.size(); ++i) {
      if (side[i].steady && std::abs(side[i].velocity_rad_s) >= floor_rad_s) {
        kept.push_back(side[i]);
      }
    }
  }
  std::sort(kept.begin(), kept.end(), SlowerThan);
  return kept;
}

// Throws core::ConfigError when the data cannot determine the model.
void RequireEnoughData(const FitData& data, std::size_t steady_plateaus,
                       const FitOptions& options) {
  const std::size_t static_size = StaticBlockSize(options.model);
  if (steady_plateaus <= static_size) {
    throw core::ConfigError("the data has " + std::to_string(steady_plateaus) +
                            " steadily sliding velocity-sweep plateaus (" +
                            (data.files.empty() ? std::string("no files") : Join(data.files)) +
                            "); the " + FrictionModelName(options.model) + " fit needs more than " +
                            std::to_string(static_size) +
                            " (record one with: stiction excite --experiment velocity-sweep)");
  }
  if (options.model == FrictionModelType::kLuGre && data.dynamic.empty()) {
    throw core::ConfigError(
        "the lugre fit needs presliding or trajectory data for sigma0 and "
        "sigma1 besides the velocity sweep (" +
        Join(data.files) + "); record them with: stiction excite --experiment presliding");
  }
}

// ---- the static stage: the sweep map ----------------------------------------

// The static block's start from the friction's share of the map (a load or
// spring torque would swamp the raw plateau torques); `points` slowest first.
StaticValues StaticStartValues(const std::vector<SweepPoint>& points, FrictionModelType model) {
  double min_torque = 1e300;
  for (const SweepPoint& p : points) min_torque = std::min(min_torque, p.friction_share_nm);
  const SweepPoint& slowest = points.front();
  const SweepPoint& fastest = points.back();
  const double fc0 = std::max(min_torque, 1e-3);
  const double sigma2_0 =
      std::max((fastest.friction_share_nm - fc0) / std::abs(fastest.velocity_rad_s), 1e-3);
  const double fs0 = std::max(slowest.friction_share_nm, 1.05 * fc0);
  double vs0 = 0.0;
  for (const SweepPoint& p : points) {
    if (vs0 == 0.0 &&
        p.friction_share_nm - sigma2_0 * std::abs(p.velocity_rad_s) < 0.5 * (fs0 + fc0)) {
      vs0 = std::abs(p.velocity_rad_s);
    }
  }
  if (vs0 == 0.0) vs0 = std::sqrt(std::abs(slowest.velocity_rad_s * fastest.velocity_rad_s));
  StaticValues log_static{};
  log_static[StaticBlock::kLogCoulomb] = std::log(fc0);
  log_static[StaticBlock::kLogStaticExcess] = std::log(fs0 - fc0);
  log_static[StaticBlock::kLogStribeckVelocity] = std::log(vs0);
  log_static[StaticBlock::kLogSigma2] = std::log(sigma2_0);
  if (model == FrictionModelType::kCoulombViscous) {
    log_static[StaticBlock::kCoulombViscousLogSigma2] = std::log(sigma2_0);
  }
  return log_static;
}

// The joint block's start: the given terms at their values (C is always
// given), the fitted ones at 0.
JointValues JointStartValues(const FitOptions& options) {
  JointValues joint{};
  joint[JointBlock::kViscous] = options.viscous_nm_s_rad;
  joint[JointBlock::kStiffness] = options.known_stiffness_nm_rad.value_or(0.0);
  joint[JointBlock::kGravity] = options.known_gravity_nm.value_or(0.0);
  joint[JointBlock::kLoad] = options.known_load_nm.value_or(0.0);
  return joint;
}

std::vector<int> GivenJointTerms(const FitOptions& options) {
  std::vector<int> given = {JointBlock::kViscous};
  if (options.known_stiffness_nm_rad) given.push_back(JointBlock::kStiffness);
  if (options.known_gravity_nm) given.push_back(JointBlock::kGravity);
  if (options.known_load_nm) given.push_back(JointBlock::kLoad);
  return given;
}

bool Contains(const std::vector<int>& terms, int term) {
  return std::find(terms.begin(), terms.end(), term) != terms.end();
}

// One residual per plateau on [static block, joint block]; the joint terms
// `held` (sorted) keep their values.
std::unique_ptr<ceres::Problem> BuildStaticProblem(const std::vector<SweepPoint>& points,
                                                   const FitOptions& options,
                                                   const std::vector<int>& held,
                                                   FitParameters& parameters) {
  auto problem = std::make_unique<ceres::Problem>(ceres::Problem::Options{});
  for (const SweepPoint& p : points) {
    const PlateauLoad plateau{p.velocity_rad_s, p.mean_position_rad, p.mean_sin_position};
    ceres::CostFunction* cost = options.model == FrictionModelType::kCoulombViscous
                                    ? CoulombViscousSweepResidual::Create(plateau, p.mean_torque_nm)
                                    : StribeckSweepResidual::Create(plateau, p.mean_torque_nm);
    ceres::LossFunction* loss =
        options.huber_scale_nm > 0.0 ? new ceres::HuberLoss(options.huber_scale_nm) : nullptr;
    problem->AddResidualBlock(cost, loss, parameters.log_static.data(), parameters.joint.data());
  }
  if (held.size() == JointBlock::kSize) {
    problem->SetParameterBlockConstant(parameters.joint.data());
  } else {
    problem->SetManifold(parameters.joint.data(),
                         new ceres::SubsetManifold(JointBlock::kSize, held));
  }
  return problem;
}

// One solve of the sweep map, its report (without data and files) and the
// covariance over [static block, joint block if a term is free].
struct StaticPass {
  StageReport report;
  std::optional<Eigen::MatrixXd> covariance;
};

StaticPass SolveStaticPass(const std::vector<SweepPoint>& points, const FitOptions& options,
                           const std::vector<int>& held, FitParameters& parameters) {
  const std::unique_ptr<ceres::Problem> problem =
      BuildStaticProblem(points, options, held, parameters);
  const ceres::Solver::Summary summary = SolveProblem("static", options, *problem);
  const std::size_t static_size = StaticBlockSize(options.model);
  const std::size_t free_terms = JointBlock::kSize - held.size();
  StaticPass pass;
  pass.report.name = "static";
  pass.report.residual_unit = "N·m";
  std::size_t n = 0;
  const double rss = ResidualSumOfSquares(*problem, &n);
  FillStage(pass.report, summary, rss, n, static_size + free_terms, 1.0);
  std::vector<Block> blocks = {{parameters.log_static.data(), static_cast<int>(static_size)}};
  if (free_terms > 0) blocks.push_back({parameters.joint.data(), JointBlock::kSize});
  pass.covariance = Covariance(*problem, blocks, rss, n);
  pass.report.covariance_ok = pass.covariance.has_value();
  return pass;
}

// The fitted joint terms (all but `held`) that are negligible: their largest
// torque over the sweep's positions below negligible_joint_torque_fraction of
// Fc, or within 3 standard errors of 0 (`covariance` from SolveStaticPass).
std::vector<int> NegligibleJointTerms(const std::vector<SweepPoint>& points,
                                      const FitOptions& options, const std::vector<int>& held,
                                      const FitParameters& parameters,
                                      const Eigen::MatrixXd& covariance) {
  double max_position = 0.0;
  double max_sin = 0.0;
  for (const SweepPoint& p : points) {
    max_position = std::max(max_position, std::abs(p.mean_position_rad));
    max_sin = std::max(max_sin, std::abs(p.mean_sin_position));
  }
  JointValues reach{};  // the largest |factor| each term multiplies
  reach[JointBlock::kStiffness] = max_position;
  reach[JointBlock::kGravity] = max_sin;
  reach[JointBlock::kLoad] = 1.0;
  const double coulomb = std::exp(parameters.log_static[StaticBlock::kLogCoulomb]);
  const std::size_t static_size = StaticBlockSize(options.model);
  std::vector<int> negligible;
  for (int i = JointBlock::kStiffness; i < JointBlock::kSize; ++i) {  // C is always given
    if (Contains(held, i)) continue;
    const bool small = std::abs(parameters.joint[i]) * reach[i] <
                       options.negligible_joint_torque_fraction * coulomb;
    const Eigen::Index row = static_cast<Eigen::Index>(static_size) + i;
    const bool insignificant =
        std::abs(parameters.joint[i]) < 3.0 * std::sqrt(covariance(row, row));
    if (small || insignificant) negligible.push_back(i);
  }
  return negligible;
}

// The static stage's outcome: the report and covariance of its last pass, and
// the fitted joint terms it held at 0.
struct StaticStage {
  StageReport report;
  std::optional<Eigen::MatrixXd> covariance;
  std::vector<int> negligible;
  std::vector<int> unidentifiable;
};

std::vector<std::string> JointTermNames(const std::vector<int>& terms) {
  std::vector<std::string> names;
  for (const int i : terms) names.push_back(kJointTermNames[static_cast<std::size_t>(i)]);
  return names;
}

// Up to two passes, each from the same start of the static block: a fitted
// joint term that turns out negligible (NegligibleJointTerms), or all of them
// when the covariance is rank-deficient (the map cannot tell them from the
// friction: a static model that misses the Stribeck dip bends them into it),
// is held at 0 and the map solved again. Such a term changes nothing the data
// can show, but left at its tiny value it perturbs a trajectory's
// prediction-error fit (an open-loop reversal is unstable: 1e-7 N·m of load
// there moves M by 10 %). The other joint terms start the second pass from
// the first one's estimate.
StaticStage FitStaticStage(const std::vector<SweepPoint>& points, std::size_t plateaus,
                           const std::vector<std::string>& files, const FitOptions& options,
                           const std::vector<int>& given, FitParameters& parameters) {
  const StaticValues start = parameters.log_static;
  StaticStage stage;
  for (int pass = 0; pass < 2; ++pass) {
    parameters.log_static = start;
    std::vector<int> held = given;
    held.insert(held.end(), stage.negligible.begin(), stage.negligible.end());
    held.insert(held.end(), stage.unidentifiable.begin(), stage.unidentifiable.end());
    std::sort(held.begin(), held.end());
    StaticPass solved = SolveStaticPass(points, options, held, parameters);
    stage.report = std::move(solved.report);
    stage.covariance = std::move(solved.covariance);
    if (pass == 1 || !stage.report.usable) break;
    if (!stage.covariance) {
      for (int i = JointBlock::kStiffness; i < JointBlock::kSize; ++i) {
        if (!Contains(held, i)) stage.unidentifiable.push_back(i);
      }
      if (stage.unidentifiable.empty()) break;
      for (const int i : stage.unidentifiable) parameters.joint[i] = 0.0;
      continue;
    }
    stage.negligible = NegligibleJointTerms(points, options, held, parameters, *stage.covariance);
    if (stage.negligible.empty()) break;
    for (const int i : stage.negligible) parameters.joint[i] = 0.0;
  }
  stage.report.data =
      StaticStageData(points.size(), plateaus, options.huber_scale_nm,
                      JointTermNames(stage.negligible), JointTermNames(stage.unidentifiable));
  stage.report.files = files;
  return stage;
}

// Marks the terms `which` as held at their value by `stage`.
void Hold(std::vector<ParameterEstimate>& estimates, const std::vector<int>& which,
          const char* stage) {
  for (const int i : which) {
    ParameterEstimate& e = estimates[static_cast<std::size_t>(i)];
    e.stage = stage;
    e.standard_error = 0.0;
    e.identifiable = true;
  }
}

// The friction's static parameters (natural, from the log block) and the
// joint terms, the held ones marked by why.
void AddStaticEstimates(const StaticStage& stage, const FitOptions& options,
                        const std::vector<int>& given, const FitParameters& parameters,
                        std::vector<ParameterEstimate>& out) {
  const std::size_t static_size = StaticBlockSize(options.model);
  const NaturalStatic natural = StaticNatural(options.model, parameters.log_static);
  std::optional<Eigen::MatrixXd> friction_cov;
  if (stage.covariance) friction_cov = stage.covariance->topLeftCorner(static_size, static_size);
  AddEstimates(out, "static", natural.names, natural.values, natural.jacobian, friction_cov);
  const std::size_t free_joint_terms =
      JointBlock::kSize - given.size() - stage.negligible.size() - stage.unidentifiable.size();
  std::optional<Eigen::MatrixXd> joint_cov;
  if (stage.covariance && free_joint_terms > 0) {
    joint_cov = stage.covariance->bottomRightCorner(JointBlock::kSize, JointBlock::kSize);
  }
  std::vector<ParameterEstimate> terms;
  AddEstimates(terms, "static", kJointTermNames,
               Eigen::Map<const Eigen::Vector4d>(parameters.joint.data()),
               Eigen::Matrix4d::Identity(), joint_cov);
  Hold(terms, given, "given");
  Hold(terms, stage.unidentifiable, "unidentifiable");
  Hold(terms, stage.negligible, "negligible");
  out.insert(out.end(), terms.begin(), terms.end());
}

// ---- the dynamic stage: simulation error of presliding/trajectory runs ---------

// The runs, prepared once for every solve.
struct DynamicRuns {
  std::vector<const Recording*> runs;
  std::vector<bool> is_trajectory;             // else presliding
  std::vector<std::vector<double>> periods_s;  // per run, per sample
  std::size_t samples{0};
  std::size_t trajectories{0};
};

DynamicRuns PrepareDynamicRuns(const std::vector<const Recording*>& dynamic,
                               const FitOptions& options) {
  DynamicRuns runs;
  runs.runs = dynamic;
  for (const Recording* r : dynamic) {
    runs.samples += r->size();
    runs.is_trajectory.push_back(ClassifyRecording(*r, options.min_plateau_samples) ==
                                 RecordingKind::kTrajectory);
    if (runs.is_trajectory.back()) ++runs.trajectories;
    std::vector<double> periods(r->size());
    for (std::size_t k = 0; k + 1 < r->size(); ++k) periods[k] = r->time_s[k + 1] - r->time_s[k];
    periods.back() = periods.size() > 1 ? periods[periods.size() - 2] : 0.0;
    runs.periods_s.push_back(std::move(periods));
  }
  return runs;
}

// The integration for the data's rate: sub-steps no longer than max_substep_s
// at the median sample period (unless a count is given).
int Substeps(const DynamicRuns& runs, const FitOptions& options) {
  if (options.simulation_substeps != 0) return options.simulation_substeps;
  std::vector<double> all;
  for (const std::vector<double>& periods : runs.periods_s) {
    all.insert(all.end(), periods.begin(), periods.end());
  }
  std::nth_element(all.begin(), all.begin() + static_cast<std::ptrdiff_t>(all.size() / 2),
                   all.end());
  const double median_s = all[all.size() / 2];
  return std::clamp(static_cast<int>(std::ceil(median_s / options.max_substep_s - 1e-9)), 1, 1000);
}

// The dynamic block's start: σ0 from the first presliding run's torque span
// over its position span (else Fs / 0.5 mrad), M the given or the initial
// inertia, σ1 = 0.6·sqrt(σ0·M).
DynamicValues DynamicStartValues(const DynamicRuns& runs, const FitOptions& options,
                                 const StaticValues& log_static) {
  const double fs = std::exp(log_static[StaticBlock::kLogCoulomb]) +
                    std::exp(log_static[StaticBlock::kLogStaticExcess]);
  double sigma0_0 = fs / 5e-4;
  for (std::size_t i = 0; i < runs.runs.size(); ++i) {
    if (runs.is_trajectory[i]) continue;
    const Recording* r = runs.runs[i];
    const auto [tmin, tmax] =
        std::minmax_element(r->applied_torque_nm.begin(), r->applied_torque_nm.end());
    const auto [pmin, pmax] =
        std::minmax_element(r->measured_position_rad.begin(), r->measured_position_rad.end());
    if (*pmax > *pmin) sigma0_0 = (*tmax - *tmin) / (*pmax - *pmin);
    break;
  }
  const double inertia0 = options.known_inertia_kg_m2.value_or(options.initial_inertia_kg_m2);
  DynamicValues log_dynamic{};
  log_dynamic[DynamicBlock::kLogSigma0] = std::log(sigma0_0);
  log_dynamic[DynamicBlock::kLogSigma1] = std::log(0.6 * std::sqrt(sigma0_0 * inertia0));
  log_dynamic[DynamicBlock::kLogInertia] = std::log(inertia0);
  return log_dynamic;
}

// Whether the dynamic stage moves static entries (all, or ln(Fs − Fc) alone).
bool StaticMovesInDynamicStage(const FitOptions& options) {
  return options.refine_static_in_dynamic_stage || options.static_level_from_dynamic_data;
}

std::size_t DynamicFreeParameters(const FitOptions& options) {
  std::size_t free_parameters = DynamicBlock::kSize;
  if (options.refine_static_in_dynamic_stage) free_parameters += StaticBlock::kSize;
  if (!options.refine_static_in_dynamic_stage && options.static_level_from_dynamic_data) {
    free_parameters += 1;
  }
  if (options.known_inertia_kg_m2) --free_parameters;
  return free_parameters;
}

// One residual block per run on [static, dynamic, joint block]: trajectories
// as prediction error through the observer at `observer_hz`, presliding runs
// as pure simulation error. The joint block is held at the sweep's estimate,
// the static block moves as the options say, a given M is held.
std::unique_ptr<ceres::Problem> BuildDynamicProblem(const DynamicRuns& runs, int substeps,
                                                    double observer_hz, const FitOptions& options,
                                                    FitParameters& parameters) {
  auto problem = std::make_unique<ceres::Problem>(ceres::Problem::Options{});
  for (std::size_t i = 0; i < runs.runs.size(); ++i) {
    problem->AddResidualBlock(
        LuGreSimulationResidual::Create(
            runs.runs[i]->applied_torque_nm, runs.runs[i]->measured_position_rad, runs.periods_s[i],
            substeps, options.position_scale_rad, runs.is_trajectory[i] ? observer_hz : 0.0,
            options.richardson_extrapolation),
        nullptr, parameters.log_static.data(), parameters.log_dynamic.data(),
        parameters.joint.data());
  }
  problem->SetParameterBlockConstant(parameters.joint.data());
  if (options.refine_static_in_dynamic_stage) {
    // all four static parameters move
  } else if (options.static_level_from_dynamic_data) {
    // Only ln(Fs − Fc) moves: Fs from the break-away behaviour.
    problem->SetManifold(
        parameters.log_static.data(),
        new ceres::SubsetManifold(StaticBlock::kSize,
                                  {StaticBlock::kLogCoulomb, StaticBlock::kLogStribeckVelocity,
                                   StaticBlock::kLogSigma2}));
  } else {
    problem->SetParameterBlockConstant(parameters.log_static.data());
  }
  if (options.known_inertia_kg_m2) {
    problem->SetManifold(
        parameters.log_dynamic.data(),
        new ceres::SubsetManifold(DynamicBlock::kSize, {DynamicBlock::kLogInertia}));
  }
  return problem;
}

// The blocks' values after one solve, to step back to.
struct DynamicEstimate {
  StaticValues log_static{};
  DynamicValues log_dynamic{};
};

// One problem per bandwidth (they share the parameter blocks), each solved
// from the previous one's estimate.
struct DynamicSchedule {
  std::vector<std::unique_ptr<ceres::Problem>> problems;
  std::vector<DynamicEstimate> estimates;
  ceres::Solver::Summary last;  // the last solve's
  int iterations{0};            // over all solves
  double time_s{0.0};
};

// One solve per observer bandwidth of the schedule, each from the last one's
// estimate (continuation: a high bandwidth keeps the prediction error smooth
// and convex enough from the start values; the lower final one injects less
// encoder noise into the simulated state). Stops at an unusable solve.
DynamicSchedule SolveDynamicSchedule(const DynamicRuns& runs, int substeps,
                                     const std::vector<double>& schedule, const FitOptions& options,
                                     FitParameters& parameters) {
  DynamicSchedule solved;
  for (const double observer_hz : schedule) {
    solved.problems.push_back(
        BuildDynamicProblem(runs, substeps, observer_hz, options, parameters));
    solved.last = SolveProblem(runs.trajectories > 0
                                   ? "dynamic, observer " + core::FormatValue(observer_hz) + " Hz"
                                   : std::string("dynamic"),
                               options, *solved.problems.back());
    solved.iterations += static_cast<int>(solved.last.iterations.size()) - 1;
    solved.time_s += solved.last.total_time_in_seconds;
    solved.estimates.push_back({parameters.log_static, parameters.log_dynamic});
    if (!solved.last.IsSolutionUsable()) break;
  }
  return solved;
}

// The solve the stage reports, its covariance over the free blocks (a held M
// is left out) and RSS.
struct ReportedSolve {
  std::size_t index{0};
  std::optional<Eigen::MatrixXd> covariance;
  double rss{0.0};
  std::size_t residuals{0};
};

// The last solve whose covariance is full rank: on noise-free data the lowest
// bandwidth can leave the Jacobian ill-conditioned (the innovation is
// rounding, its sensitivities huge) while the estimate is exact. None: the
// last solve, without covariance. Leaves the blocks at its estimate.
ReportedSolve ChooseReportedSolve(const DynamicSchedule& solved, const FitOptions& options,
                                  FitParameters& parameters) {
  std::vector<Block> blocks;
  if (StaticMovesInDynamicStage(options)) {
    blocks.push_back({parameters.log_static.data(), StaticBlock::kSize});
  }
  blocks.push_back({parameters.log_dynamic.data(), DynamicBlock::kSize});
  const auto step_back_to = [&](std::size_t step) {
    parameters.log_static = solved.estimates[step].log_static;
    parameters.log_dynamic = solved.estimates[step].log_dynamic;
  };
  const std::size_t last = solved.problems.size() - 1;
  ReportedSolve reported;
  reported.index = last;
  for (std::size_t step = solved.problems.size(); step-- > 0;) {
    step_back_to(step);
    reported.rss = ResidualSumOfSquares(*solved.problems[step], &reported.residuals);
    reported.covariance =
        Covariance(*solved.problems[step], blocks, reported.rss, reported.residuals);
    reported.index = step;
    if (reported.covariance || !solved.last.IsSolutionUsable()) break;
  }
  if (!reported.covariance) {
    reported.index = last;
    step_back_to(last);
    reported.rss = ResidualSumOfSquares(*solved.problems[last], &reported.residuals);
  }
  return reported;
}

StageReport DynamicStageReport(const DynamicRuns& runs, int substeps,
                               const std::vector<double>& schedule, const DynamicSchedule& solved,
                               const ReportedSolve& reported, const std::vector<std::string>& files,
                               const FitOptions& options) {
  DynamicStageDescription description;
  description.runs = runs.runs.size();
  description.samples = runs.samples;
  description.trajectories = runs.trajectories;
  description.substeps = substeps;
  description.richardson_extrapolation = options.richardson_extrapolation;
  description.observer_hz.assign(
      schedule.begin(), schedule.begin() + static_cast<std::ptrdiff_t>(solved.problems.size()));
  description.reported_solve = reported.index;
  description.refine_static = options.refine_static_in_dynamic_stage;
  description.static_level = options.static_level_from_dynamic_data;
  StageReport stage;
  stage.name = "dynamic";
  stage.data = DynamicStageData(description);
  stage.files = files;
  stage.residual_unit = "rad";
  FillStage(stage, solved.last, reported.rss, reported.residuals, DynamicFreeParameters(options),
            options.position_scale_rad);
  stage.iterations = solved.iterations;
  stage.time_s = solved.time_s;
  stage.covariance_ok = reported.covariance.has_value();
  return stage;
}

// σ0, σ1 and M, and the static estimates the stage refined (all of them, or
// Fs alone: the others, and their errors, stay the sweep's).
void AddDynamicEstimates(const ReportedSolve& reported, const FitOptions& options,
                         const FitParameters& parameters, std::vector<ParameterEstimate>& out) {
  if (StaticMovesInDynamicStage(options)) {
    const NaturalStatic natural = StaticNatural(options.model, parameters.log_static);
    std::optional<Eigen::MatrixXd> static_cov;
    if (reported.covariance) {
      static_cov = reported.covariance->topLeftCorner(StaticBlock::kSize, StaticBlock::kSize);
    }
    std::vector<ParameterEstimate> refined;
    AddEstimates(refined, "dynamic", natural.names, natural.values, natural.jacobian, static_cov);
    for (const ParameterEstimate& r : refined) {
      if (!options.refine_static_in_dynamic_stage && r.name != "static_nm") continue;
      for (ParameterEstimate& e : out) {
        if (e.name == r.name) e = r;
      }
    }
  }
  const Eigen::Vector3d values(std::exp(parameters.log_dynamic[DynamicBlock::kLogSigma0]),
                               std::exp(parameters.log_dynamic[DynamicBlock::kLogSigma1]),
                               std::exp(parameters.log_dynamic[DynamicBlock::kLogInertia]));
  const Eigen::MatrixXd jacobian = values.asDiagonal();
  std::optional<Eigen::MatrixXd> dynamic_cov;
  if (reported.covariance) {
    dynamic_cov = reported.covariance->bottomRightCorner(DynamicBlock::kSize, DynamicBlock::kSize);
  }
  std::vector<ParameterEstimate> dynamic;
  AddEstimates(dynamic, "dynamic", kDynamicNames, values, jacobian, dynamic_cov);
  if (options.known_inertia_kg_m2) Hold(dynamic, {DynamicBlock::kLogInertia}, "given");
  out.insert(out.end(), dynamic.begin(), dynamic.end());
}

// The dynamic stage, from the static stage's estimate: its report goes to
// result.stages, its estimates to result.parameters.
void FitDynamicStage(const FitData& data, const FitOptions& options, FitParameters& parameters,
                     FitResult& result) {
  const DynamicRuns runs = PrepareDynamicRuns(data.dynamic, options);
  parameters.log_dynamic = DynamicStartValues(runs, options, parameters.log_static);
  const int substeps = Substeps(runs, options);
  result.simulation_substeps = substeps;
  result.richardson_extrapolation = options.richardson_extrapolation;
  const std::vector<double> schedule =
      runs.trajectories > 0 ? options.trajectory_observer_hz : std::vector<double>{0.0};
  const DynamicSchedule solved =
      SolveDynamicSchedule(runs, substeps, schedule, options, parameters);
  const ReportedSolve reported = ChooseReportedSolve(solved, options, parameters);
  result.stages.push_back(
      DynamicStageReport(runs, substeps, schedule, solved, reported, data.dynamic_files, options));
  AddDynamicEstimates(reported, options, parameters, result.parameters);
}

// ---- the friction parameters and the verdict ------------------------------

core::FrictionParams FittedFriction(const FitResult& result, FrictionModelType model) {
  const auto value = [&result](const char* name) {
    const ParameterEstimate* p = result.Find(name);
    return p ? p->estimate : 0.0;
  };
  core::FrictionParams f;
  f.model = model;
  f.coulomb_nm = value("coulomb_nm");
  f.sigma2_nm_s_rad = value("sigma2_nm_s_rad");
  f.static_nm = model == FrictionModelType::kCoulombViscous ? f.coulomb_nm : value("static_nm");
  f.stribeck_velocity_rad_s = model == FrictionModelType::kCoulombViscous
                                  ? core::FrictionParams{}.stribeck_velocity_rad_s
                                  : value("stribeck_velocity_rad_s");
  if (model == FrictionModelType::kLuGre) {
    f.sigma0_nm_rad = value("sigma0_nm_rad");
    f.sigma1_nm_s_rad = value("sigma1_nm_s_rad");
  }
  return f;
}

// Why the fit is not usable ("" when it is): an unusable stage, a missing
// dynamic stage, an absurd estimate or an invalid model.
std::string FitFailure(const FitResult& result, FrictionModelType model) {
  for (const StageReport& stage : result.stages) {
    if (!stage.usable) {
      return "the " + stage.name + " stage is not usable: Ceres terminated with " +
             stage.termination + " (" + stage.message + ")";
    }
  }
  if (model == FrictionModelType::kLuGre && result.stages.size() < 2) {
    return "the dynamic stage did not run";
  }
  const std::string absurd = CheckRanges(result.parameters);
  if (!absurd.empty()) return "absurd estimate: " + absurd;
  try {
    result.friction.Validate("friction");
  } catch (const core::ValidationError& e) {
    return std::string("the fitted model is invalid: ") + e.what();
  }
  return "";
}

}  // namespace

FitResult FitFriction(const std::vector<Recording>& recordings, const FitOptions& options) {
  options.Validate();
  FitResult result;
  FitData data = SortByKind(recordings, options);
  result.data_files = data.files;
  SetFrictionShares(data.points);
  const std::vector<SweepPoint> points = SteadyPlateaus(data.points, options.sweep_speed_margin);
  RequireEnoughData(data, points.size(), options);
  result.sweep_points = points.size();

  FitParameters parameters;
  parameters.log_static = StaticStartValues(points, options.model);
  parameters.joint = JointStartValues(options);
  const std::vector<int> given = GivenJointTerms(options);
  const StaticStage static_stage =
      FitStaticStage(points, data.points.size(), data.sweep_files, options, given, parameters);
  result.stages.push_back(static_stage.report);
  AddStaticEstimates(static_stage, options, given, parameters, result.parameters);

  if (options.model == FrictionModelType::kLuGre && static_stage.report.usable) {
    FitDynamicStage(data, options, parameters, result);
  }

  result.friction = FittedFriction(result, options.model);
  result.failure = FitFailure(result, options.model);
  result.usable = result.failure.empty();
  return result;
}

}  // namespace stiction::identification
