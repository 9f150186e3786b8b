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

// The joint block's entries (cost_functors.h), as the joint file names them.
const std::vector<std::string> kJointTermNames = {"viscous_nm_s_rad", "stiffness_nm_rad",
                                                  "gravity_nm", "load_nm"};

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

// Natural static parameters and d(natural)/d(log) for the static block.
void StaticNatural(FrictionModelType model, const double* log_static, Eigen::VectorXd& values,
                   Eigen::MatrixXd& jacobian, std::vector<std::string>& names) {
  if (model == FrictionModelType::kCoulombViscous) {
    names = {"coulomb_nm", "sigma2_nm_s_rad"};
    values = Eigen::Vector2d(std::exp(log_static[0]), std::exp(log_static[1]));
    jacobian = values.asDiagonal();
    return;
  }
  names = {"coulomb_nm", "static_nm", "stribeck_velocity_rad_s", "sigma2_nm_s_rad"};
  const double fc = std::exp(log_static[0]);
  const double delta = std::exp(log_static[1]);
  values = Eigen::Vector4d(fc, fc + delta, std::exp(log_static[2]), std::exp(log_static[3]));
  jacobian = Eigen::MatrixXd::Zero(4, 4);
  jacobian(0, 0) = fc;
  jacobian(1, 0) = fc;
  jacobian(1, 1) = delta;
  jacobian(2, 2) = values(2);
  jacobian(3, 3) = values(3);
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

FitResult FitFriction(const std::vector<Recording>& recordings, const FitOptions& options) {
  options.Validate();
  const bool lugre = options.model == FrictionModelType::kLuGre;
  FitResult result;
  std::vector<SweepPoint> points;
  std::vector<std::string> sweep_files;
  std::vector<const Recording*> dynamic;
  std::vector<std::string> dynamic_files;
  for (const Recording& r : recordings) {
    result.data_files.push_back(r.source);
    const RecordingKind kind = ClassifyRecording(r, options.min_plateau_samples);
    if (kind == RecordingKind::kVelocitySweep) {
      const std::vector<SweepPoint> p =
          ExtractSweepPoints(r, options.settled_fraction, options.min_plateau_samples);
      points.insert(points.end(), p.begin(), p.end());
      sweep_files.push_back(r.source);
    } else {
      dynamic.push_back(&r);
      dynamic_files.push_back(r.source);
    }
  }
  // Keep the plateaus on which the joint slid steadily: per direction, the
  // ones faster than the peak of the measured map |τ̄|(|v|) (below the peak
  // the mean torque falls again with decreasing speed: stick-slip or bristle
  // dither, not the steady-state curve, which is non-increasing there), and
  // not flagged as stick-slip by the line test.
  const std::size_t plateaus = points.size();
  {
    // The friction's share of a plateau's torque: the odd part of the map,
    // (τ̄(v) − τ̄(−v))/2 over the pair of plateaus at ±v, which run over the
    // same positions, so a load, spring or gravity torque (the even part)
    // drops out of it. |τ̄| where a plateau has no partner.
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
    std::vector<SweepPoint> kept;
    for (const double direction : {1.0, -1.0}) {
      std::vector<SweepPoint> side;
      for (const SweepPoint& p : points) {
        if (p.velocity_rad_s * direction > 0.0) side.push_back(p);
      }
      std::sort(side.begin(), side.end(), [](const SweepPoint& a, const SweepPoint& b) {
        return std::abs(a.velocity_rad_s) < std::abs(b.velocity_rad_s);
      });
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
          peak == 0 ? 0.0 : options.sweep_speed_margin * std::abs(side[peak].velocity_rad_s);
      for (std::size_t i = peak == 0 ? 0 : peak + 1; i < side.size(); ++i) {
        if (side[i].steady && std::abs(side[i].velocity_rad_s) >= floor_rad_s) {
          kept.push_back(side[i]);
        }
      }
    }
    points = kept;
  }
  const std::size_t static_size = options.model == FrictionModelType::kCoulombViscous ? 2 : 4;
  if (points.size() <= static_size) {
    throw core::ConfigError(
        "the data has " + std::to_string(points.size()) +
        " steadily sliding velocity-sweep plateaus (" +
        (recordings.empty() ? std::string("no files") : Join(result.data_files)) + "); the " +
        FrictionModelName(options.model) + " fit needs more than " + std::to_string(static_size) +
        " (record one with: stiction excite --experiment velocity-sweep)");
  }
  if (lugre && dynamic.empty()) {
    throw core::ConfigError(
        "the lugre fit needs presliding or trajectory data for sigma0 and "
        "sigma1 besides the velocity sweep (" +
        Join(result.data_files) + "); record them with: stiction excite --experiment presliding");
  }
  result.sweep_points = points.size();

  // ---- static stage: the sweep map --------------------------------------------
  std::sort(points.begin(), points.end(), [](const SweepPoint& a, const SweepPoint& b) {
    return std::abs(a.velocity_rad_s) < std::abs(b.velocity_rad_s);
  });
  // Start values from the friction's share of the map (a load or spring
  // torque would swamp the raw plateau torques).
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

  double log_static[4] = {std::log(fc0), std::log(fs0 - fc0), std::log(vs0), std::log(sigma2_0)};
  if (static_size == 2) log_static[1] = std::log(sigma2_0);
  // The joint block [C, K, G, L]: given entries held, the others fitted from 0.
  double joint_terms[4] = {options.viscous_nm_s_rad, options.known_stiffness_nm_rad.value_or(0.0),
                           options.known_gravity_nm.value_or(0.0),
                           options.known_load_nm.value_or(0.0)};
  std::vector<int> held_joint_terms = {0};
  if (options.known_stiffness_nm_rad) held_joint_terms.push_back(1);
  if (options.known_gravity_nm) held_joint_terms.push_back(2);
  if (options.known_load_nm) held_joint_terms.push_back(3);

  ceres::Problem::Options problem_options;
  // Up to two solves: a fitted joint term that turns out negligible (its
  // torque over the sweep below negligible_joint_torque_fraction of Fc, or
  // within 3 standard errors of 0) is held at 0 and the map solved again.
  // Such a term changes nothing the data can show, but left at its tiny
  // value it perturbs a trajectory's prediction-error fit (an open-loop
  // reversal is unstable: 1e-7 N·m of load there moves M by 10 %).
  std::unique_ptr<ceres::Problem> static_problem;
  ceres::Solver::Summary static_summary;
  StageReport static_stage;
  std::optional<Eigen::MatrixXd> static_cov;
  std::vector<int> negligible;
  std::vector<int> unidentifiable;
  const double initial_log_static[4] = {log_static[0], log_static[1], log_static[2], log_static[3]};
  for (int pass = 0; pass < 2; ++pass) {
    std::copy(initial_log_static, initial_log_static + 4, log_static);
    static_problem = std::make_unique<ceres::Problem>(problem_options);
    for (const SweepPoint& p : points) {
      const PlateauLoad plateau{p.velocity_rad_s, p.mean_position_rad, p.mean_sin_position};
      ceres::CostFunction* cost =
          static_size == 2 ? CoulombViscousSweepResidual::Create(plateau, p.mean_torque_nm)
                           : StribeckSweepResidual::Create(plateau, p.mean_torque_nm);
      ceres::LossFunction* loss =
          options.huber_scale_nm > 0.0 ? new ceres::HuberLoss(options.huber_scale_nm) : nullptr;
      static_problem->AddResidualBlock(cost, loss, log_static, joint_terms);
    }
    std::vector<int> held = held_joint_terms;
    held.insert(held.end(), negligible.begin(), negligible.end());
    held.insert(held.end(), unidentifiable.begin(), unidentifiable.end());
    std::sort(held.begin(), held.end());
    const std::size_t free_terms = 4 - held.size();
    if (free_terms == 0) {
      static_problem->SetParameterBlockConstant(joint_terms);
    } else {
      static_problem->SetManifold(joint_terms, new ceres::SubsetManifold(4, held));
    }
    ProgressCallback static_callback("static", options.on_progress);
    ceres::Solve(SolverOptions(options, &static_callback), static_problem.get(), &static_summary);
    static_stage = StageReport{};
    static_stage.name = "static";
    static_stage.files = sweep_files;
    static_stage.residual_unit = "N·m";
    std::size_t n_static = 0;
    const double rss_static = ResidualSumOfSquares(*static_problem, &n_static);
    FillStage(static_stage, static_summary, rss_static, n_static, static_size + free_terms, 1.0);
    std::vector<Block> static_blocks = {{log_static, static_cast<int>(static_size)}};
    if (free_terms > 0) static_blocks.push_back({joint_terms, 4});
    static_cov = Covariance(*static_problem, static_blocks, rss_static, n_static);
    static_stage.covariance_ok = static_cov.has_value();
    if (pass == 1 || !static_summary.IsSolutionUsable()) break;
    // Which fitted terms are negligible.
    double max_position = 0.0;
    double max_sin = 0.0;
    for (const SweepPoint& p : points) {
      max_position = std::max(max_position, std::abs(p.mean_position_rad));
      max_sin = std::max(max_sin, std::abs(p.mean_sin_position));
    }
    if (!static_cov) {
      // The map cannot tell the free terms from the friction (a static model
      // that misses the Stribeck dip bends them into it): hold them at 0.
      for (int i = 1; i < 4; ++i) {
        if (std::find(held.begin(), held.end(), i) == held.end()) unidentifiable.push_back(i);
      }
      for (const int i : unidentifiable) joint_terms[i] = 0.0;
      if (unidentifiable.empty()) break;
      continue;
    }
    const double reach[4] = {0.0, max_position, max_sin, 1.0};
    const double coulomb = std::exp(log_static[0]);
    for (int i = 1; i < 4; ++i) {
      if (std::find(held.begin(), held.end(), i) != held.end()) continue;
      const bool small =
          std::abs(joint_terms[i]) * reach[i] < options.negligible_joint_torque_fraction * coulomb;
      bool insignificant = false;
      if (static_cov) {
        const Eigen::Index row = static_cast<Eigen::Index>(static_size) + i;
        insignificant = std::abs(joint_terms[i]) < 3.0 * std::sqrt((*static_cov)(row, row));
      }
      if (small || insignificant) negligible.push_back(i);
    }
    if (negligible.empty()) break;
    for (const int i : negligible) joint_terms[i] = 0.0;
  }
  const std::size_t free_joint_terms =
      4 - held_joint_terms.size() - negligible.size() - unidentifiable.size();
  const auto term_names = [](const std::vector<int>& terms) {
    std::vector<std::string> names;
    for (const int i : terms) names.push_back(kJointTermNames[static_cast<std::size_t>(i)]);
    return names;
  };
  static_stage.data = StaticStageData(points.size(), plateaus, options.huber_scale_nm,
                                      term_names(negligible), term_names(unidentifiable));
  result.stages.push_back(static_stage);
  {
    Eigen::VectorXd values;
    Eigen::MatrixXd jacobian;
    std::vector<std::string> names;
    StaticNatural(options.model, log_static, values, jacobian, names);
    std::optional<Eigen::MatrixXd> friction_cov;
    if (static_cov) friction_cov = static_cov->topLeftCorner(static_size, static_size);
    AddEstimates(result.parameters, "static", names, values, jacobian, friction_cov);
    // The joint terms, natural already; the held ones are "given".
    std::optional<Eigen::MatrixXd> joint_cov;
    if (static_cov && free_joint_terms > 0) joint_cov = static_cov->bottomRightCorner(4, 4);
    std::vector<ParameterEstimate> terms;
    AddEstimates(terms, "static", kJointTermNames, Eigen::Map<Eigen::Vector4d>(joint_terms),
                 Eigen::Matrix4d::Identity(), joint_cov);
    for (const int i : held_joint_terms) {
      terms[static_cast<std::size_t>(i)].stage = "given";
      terms[static_cast<std::size_t>(i)].standard_error = 0.0;
      terms[static_cast<std::size_t>(i)].identifiable = true;
    }
    for (const int i : unidentifiable) {
      terms[static_cast<std::size_t>(i)].stage = "unidentifiable";
      terms[static_cast<std::size_t>(i)].standard_error = 0.0;
      terms[static_cast<std::size_t>(i)].identifiable = true;
    }
    for (const int i : negligible) {
      terms[static_cast<std::size_t>(i)].stage = "negligible";
      terms[static_cast<std::size_t>(i)].standard_error = 0.0;
      terms[static_cast<std::size_t>(i)].identifiable = true;
    }
    result.parameters.insert(result.parameters.end(), terms.begin(), terms.end());
  }

  // ---- dynamic stage: simulation error of presliding/trajectory runs ---------
  double log_dynamic[3] = {0.0, 0.0, 0.0};
  if (lugre && static_stage.usable) {
    const double fs = std::exp(log_static[0]) + std::exp(log_static[1]);
    double sigma0_0 = fs / 5e-4;
    for (const Recording* r : dynamic) {
      if (ClassifyRecording(*r, options.min_plateau_samples) != RecordingKind::kPresliding)
        continue;
      const auto [tmin, tmax] =
          std::minmax_element(r->applied_torque_nm.begin(), r->applied_torque_nm.end());
      const auto [pmin, pmax] =
          std::minmax_element(r->measured_position_rad.begin(), r->measured_position_rad.end());
      if (*pmax > *pmin) sigma0_0 = (*tmax - *tmin) / (*pmax - *pmin);
      break;
    }
    const double inertia0 = options.known_inertia_kg_m2.value_or(options.initial_inertia_kg_m2);
    log_dynamic[0] = std::log(sigma0_0);
    log_dynamic[1] = std::log(0.6 * std::sqrt(sigma0_0 * inertia0));
    log_dynamic[2] = std::log(inertia0);

    // One solve per observer bandwidth of the schedule, each from the last
    // one's estimate (continuation: a high bandwidth keeps the prediction
    // error smooth and convex enough from the start values; the lower final
    // one injects less encoder noise into the simulated state). Presliding
    // runs are pure simulation error in every solve.
    // Per run, once: whether it is a trajectory, and its sample periods.
    std::size_t samples = 0;
    std::size_t trajectories = 0;
    std::vector<bool> is_trajectory;
    std::vector<std::vector<double>> run_periods;
    for (const Recording* r : dynamic) {
      samples += r->size();
      is_trajectory.push_back(ClassifyRecording(*r, options.min_plateau_samples) ==
                              RecordingKind::kTrajectory);
      if (is_trajectory.back()) ++trajectories;
      std::vector<double> periods(r->size());
      for (std::size_t k = 0; k + 1 < r->size(); ++k) periods[k] = r->time_s[k + 1] - r->time_s[k];
      periods.back() = periods.size() > 1 ? periods[periods.size() - 2] : 0.0;
      run_periods.push_back(std::move(periods));
    }
    // The integration for the data's rate: sub-steps no longer than
    // max_substep_s at the median sample period (unless a count is given).
    int substeps = options.simulation_substeps;
    if (substeps == 0) {
      std::vector<double> all;
      for (const std::vector<double>& periods : run_periods) {
        all.insert(all.end(), periods.begin(), periods.end());
      }
      std::nth_element(all.begin(), all.begin() + static_cast<std::ptrdiff_t>(all.size() / 2),
                       all.end());
      const double median_s = all[all.size() / 2];
      substeps =
          std::clamp(static_cast<int>(std::ceil(median_s / options.max_substep_s - 1e-9)), 1, 1000);
    }
    result.simulation_substeps = substeps;
    result.richardson_extrapolation = options.richardson_extrapolation;
    const std::vector<double> schedule =
        trajectories > 0 ? options.trajectory_observer_hz : std::vector<double>{0.0};
    std::size_t free_parameters = 3;
    if (options.refine_static_in_dynamic_stage) free_parameters += 4;
    if (!options.refine_static_in_dynamic_stage && options.static_level_from_dynamic_data) {
      free_parameters += 1;
    }
    if (options.known_inertia_kg_m2) --free_parameters;
    // One problem per bandwidth; the parameter blocks are shared, and each
    // solve's estimate is kept so the report can step back to it.
    std::vector<std::unique_ptr<ceres::Problem>> problems;
    std::vector<std::array<double, 7>> estimates;
    ceres::Solver::Summary dynamic_summary;
    int schedule_iterations = 0;
    double schedule_time_s = 0.0;
    for (std::size_t step = 0; step < schedule.size(); ++step) {
      const double observer_hz = schedule[step];
      problems.push_back(std::make_unique<ceres::Problem>(problem_options));
      ceres::Problem& problem = *problems.back();
      for (std::size_t i = 0; i < dynamic.size(); ++i) {
        problem.AddResidualBlock(
            LuGreSimulationResidual::Create(
                dynamic[i]->applied_torque_nm, dynamic[i]->measured_position_rad, run_periods[i],
                substeps, options.position_scale_rad, is_trajectory[i] ? observer_hz : 0.0,
                options.richardson_extrapolation),
            nullptr, log_static, log_dynamic, joint_terms);
      }
      problem.SetParameterBlockConstant(joint_terms);  // the sweep's estimate
      if (options.refine_static_in_dynamic_stage) {
        // all four static parameters move
      } else if (options.static_level_from_dynamic_data) {
        // Only ln(Fs − Fc) moves: Fs from the break-away behaviour.
        problem.SetManifold(log_static, new ceres::SubsetManifold(4, {0, 2, 3}));
      } else {
        problem.SetParameterBlockConstant(log_static);
      }
      if (options.known_inertia_kg_m2) {
        problem.SetManifold(log_dynamic, new ceres::SubsetManifold(3, {2}));
      }
      ProgressCallback dynamic_callback(
          trajectories > 0 ? "dynamic, observer " + core::FormatValue(observer_hz) + " Hz"
                           : std::string("dynamic"),
          options.on_progress);
      ceres::Solve(SolverOptions(options, &dynamic_callback), &problem, &dynamic_summary);
      schedule_iterations += static_cast<int>(dynamic_summary.iterations.size()) - 1;
      schedule_time_s += dynamic_summary.total_time_in_seconds;
      estimates.push_back({log_static[0], log_static[1], log_static[2], log_static[3],
                           log_dynamic[0], log_dynamic[1], log_dynamic[2]});
      if (!dynamic_summary.IsSolutionUsable()) break;
    }

    // Covariance over the free parameters (a held M is left out), at the
    // last bandwidth whose covariance is full rank: on noise-free data the
    // lowest bandwidth can leave the Jacobian ill-conditioned (the innovation
    // is rounding, its sensitivities huge) while the estimate is exact.
    std::vector<Block> blocks;
    const bool static_moves =
        options.refine_static_in_dynamic_stage || options.static_level_from_dynamic_data;
    if (static_moves) blocks.push_back({log_static, 4});
    blocks.push_back({log_dynamic, 3});
    std::optional<Eigen::MatrixXd> cov;
    std::size_t reported = problems.size() - 1;
    double rss = 0.0;
    std::size_t n = 0;
    for (std::size_t step = problems.size(); step-- > 0;) {
      const std::array<double, 7>& e = estimates[step];
      std::copy(e.begin(), e.begin() + 4, log_static);
      std::copy(e.begin() + 4, e.end(), log_dynamic);
      rss = ResidualSumOfSquares(*problems[step], &n);
      cov = Covariance(*problems[step], blocks, rss, n);
      reported = step;
      if (cov || !dynamic_summary.IsSolutionUsable()) break;
    }
    if (!cov) {  // none is full rank: report the last solve's estimate
      reported = problems.size() - 1;
      const std::array<double, 7>& e = estimates.back();
      std::copy(e.begin(), e.begin() + 4, log_static);
      std::copy(e.begin() + 4, e.end(), log_dynamic);
      rss = ResidualSumOfSquares(*problems.back(), &n);
    }
    StageReport stage;
    stage.name = "dynamic";
    DynamicStageDescription description;
    description.runs = dynamic.size();
    description.samples = samples;
    description.trajectories = trajectories;
    description.substeps = substeps;
    description.richardson_extrapolation = options.richardson_extrapolation;
    description.observer_hz.assign(schedule.begin(),
                                   schedule.begin() + static_cast<std::ptrdiff_t>(problems.size()));
    description.reported_solve = reported;
    description.refine_static = options.refine_static_in_dynamic_stage;
    description.static_level = options.static_level_from_dynamic_data;
    stage.data = DynamicStageData(description);
    stage.files = dynamic_files;
    stage.residual_unit = "rad";
    FillStage(stage, dynamic_summary, rss, n, free_parameters, options.position_scale_rad);
    stage.iterations = schedule_iterations;
    stage.time_s = schedule_time_s;
    stage.covariance_ok = cov.has_value();
    result.stages.push_back(stage);

    Eigen::Vector3d values(std::exp(log_dynamic[0]), std::exp(log_dynamic[1]),
                           std::exp(log_dynamic[2]));
    Eigen::MatrixXd jacobian = values.asDiagonal();
    std::optional<Eigen::MatrixXd> dyn_cov;
    if (cov) dyn_cov = cov->bottomRightCorner(3, 3);
    std::vector<std::string> names = {"sigma0_nm_rad", "sigma1_nm_s_rad", "inertia_kg_m2"};
    if (static_moves) {
      Eigen::VectorXd sv;
      Eigen::MatrixXd sj;
      std::vector<std::string> sn;
      StaticNatural(options.model, log_static, sv, sj, sn);
      std::optional<Eigen::MatrixXd> scov;
      if (cov) scov = cov->topLeftCorner(4, 4);
      std::vector<ParameterEstimate> refined;
      AddEstimates(refined, "dynamic", sn, sv, sj, scov);
      for (std::size_t i = 0; i < refined.size(); ++i) {
        // Fs alone: the other static estimates (and errors) stay the sweep's.
        if (options.refine_static_in_dynamic_stage || refined[i].name == "static_nm") {
          result.parameters[i] = refined[i];
        }
      }
    }
    AddEstimates(result.parameters, "dynamic", names, values, jacobian, dyn_cov);
    if (options.known_inertia_kg_m2) {
      ParameterEstimate& m = result.parameters.back();
      m.stage = "given";
      m.standard_error = 0.0;
      m.identifiable = true;
    }
  }

  // ---- the friction parameters and the verdict ------------------------------
  core::FrictionParams& f = result.friction;
  f.model = options.model;
  const auto value = [&result](const char* name) {
    const ParameterEstimate* p = result.Find(name);
    return p ? p->estimate : 0.0;
  };
  f.coulomb_nm = value("coulomb_nm");
  f.sigma2_nm_s_rad = value("sigma2_nm_s_rad");
  f.static_nm =
      options.model == FrictionModelType::kCoulombViscous ? f.coulomb_nm : value("static_nm");
  f.stribeck_velocity_rad_s = options.model == FrictionModelType::kCoulombViscous
                                  ? core::FrictionParams{}.stribeck_velocity_rad_s
                                  : value("stribeck_velocity_rad_s");
  if (lugre) {
    f.sigma0_nm_rad = value("sigma0_nm_rad");
    f.sigma1_nm_s_rad = value("sigma1_nm_s_rad");
  }
  for (const StageReport& stage : result.stages) {
    if (!stage.usable) {
      result.failure = "the " + stage.name + " stage is not usable: Ceres terminated with " +
                       stage.termination + " (" + stage.message + ")";
      return result;
    }
  }
  if (lugre && result.stages.size() < 2) {
    result.failure = "the dynamic stage did not run";
    return result;
  }
  result.failure = CheckRanges(result.parameters);
  if (!result.failure.empty()) {
    result.failure = "absurd estimate: " + result.failure;
    return result;
  }
  try {
    f.Validate("friction");
  } catch (const core::ValidationError& e) {
    result.failure = std::string("the fitted model is invalid: ") + e.what();
    return result;
  }
  result.usable = true;
  return result;
}

}  // namespace stiction::identification
