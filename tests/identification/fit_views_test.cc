// What the fit's plots show: the replay of a run through the fitted joint is
// the very simulation the fit's residual runs, and the static map carries the
// sweep's plateaus and the fitted curve.
#include "stiction/identification/fit_views.h"

#include <gtest/gtest.h>

#include <cmath>

#include "stiction/config/config_files.h"
#include "stiction/identification/cost_functors.h"
#include "stiction/identification/experiments.h"

namespace stiction::identification {
namespace {

const std::string kConfig = STICTION_CONFIG_DIR;

struct Fitted {
  core::JointParams joint;
  Recording sweep;
  Recording presliding;
  Recording trajectory;
  FitResult result;
};

const Fitted& Fit() {
  static const Fitted* fitted = [] {
    auto* f = new Fitted;
    f->joint = config::LoadJointFile(kConfig + "/joints/nominal.yaml");
    std::vector<core::LaneSample> sweep;
    std::vector<core::LaneSample> presliding;
    std::vector<core::LaneSample> trajectory;
    VelocitySweepParams sweep_params;
    sweep_params.profile.min_speed_rad_s = 3e-3;
    RunVelocitySweep(f->joint, sweep_params, 1,
                     [&](const core::LaneSample& s) { sweep.push_back(s); });
    RunPresliding(f->joint, PreslidingParams{}, 1,
                  [&](const core::LaneSample& s) { presliding.push_back(s); });
    TrajectoryExperimentParams trajectory_params;
    trajectory_params.duration_s = 6.0;
    RunTrajectoryExperiment(f->joint, trajectory_params, 1,
                            [&](const core::LaneSample& s) { trajectory.push_back(s); });
    f->sweep = RecordingFromSamples(sweep, "sweep");
    f->presliding = RecordingFromSamples(presliding, "presliding");
    f->trajectory = RecordingFromSamples(trajectory, "trajectory");
    // The nominal joint's own discretisation (10 sub-steps per period), so
    // the replay follows the noise-free record to rounding.
    FitOptions options;
    options.simulation_substeps = 10;
    options.richardson_extrapolation = false;
    f->result = FitFriction({f->sweep, f->presliding}, options);
    return f;
  }();
  return *fitted;
}

// θ̂_k = θm_k − r_k·scale from the fit's own residual at the estimate.
std::vector<double> FunctorPositions(const Recording& r, const FitResult& result,
                                     double observer_hz) {
  std::vector<double> periods(r.size());
  for (std::size_t k = 0; k + 1 < r.size(); ++k) periods[k] = r.time_s[k + 1] - r.time_s[k];
  periods.back() = periods[periods.size() - 2];
  const LuGreSimulationResidual residual(r.applied_torque_nm, r.measured_position_rad, periods,
                                         result.simulation_substeps, 1.0, observer_hz,
                                         result.richardson_extrapolation);
  const core::FrictionParams& f = result.friction;
  const double log_static[4] = {std::log(f.coulomb_nm), std::log(f.static_nm - f.coulomb_nm),
                                std::log(f.stribeck_velocity_rad_s), std::log(f.sigma2_nm_s_rad)};
  const double log_dynamic[3] = {std::log(f.sigma0_nm_rad), std::log(f.sigma1_nm_s_rad),
                                 std::log(result.Find("inertia_kg_m2")->estimate)};
  const FittedJointTerms terms = JointTermsOf(result);
  const double joint[4] = {terms.joint.viscous, terms.joint.stiffness, terms.joint.gravity,
                           terms.load.constant};
  std::vector<double> r_k(r.size());
  residual(log_static, log_dynamic, joint, r_k.data());
  std::vector<double> theta(r.size());
  for (std::size_t k = 0; k < r.size(); ++k) theta[k] = r.measured_position_rad[k] - r_k[k];
  return theta;
}

double MaxDifference(const std::vector<double>& a, const std::vector<double>& b) {
  double worst = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k) worst = std::max(worst, std::abs(a[k] - b[k]));
  return worst;
}

TEST(ReplayRun, IsTheSimulationTheFitsResidualRuns) {
  const Fitted& f = Fit();
  ASSERT_TRUE(f.result.usable) << f.result.failure;
  const RunView presliding = ReplayRun(f.presliding, f.result, FitOptions{});
  EXPECT_EQ(presliding.kind, RecordingKind::kPresliding);
  EXPECT_EQ(presliding.observer_hz, 0.0);
  ASSERT_EQ(presliding.simulated_position_rad.size(), f.presliding.size());
  EXPECT_LT(MaxDifference(presliding.simulated_position_rad,
                          FunctorPositions(f.presliding, f.result, 0.0)),
            1e-15);
  // Noise-free data and a good fit: the replay follows the record, and the
  // simulated friction balances the applied torque while the joint holds.
  EXPECT_LT(MaxDifference(presliding.simulated_position_rad, presliding.measured_position_rad),
            1e-6);
  const std::size_t quiet = presliding.time_s.size() - 2;  // at rest at the end
  EXPECT_NEAR(presliding.simulated_friction_nm[quiet], presliding.applied_torque_nm[quiet], 1e-3);

  const RunView trajectory = ReplayRun(f.trajectory, f.result, FitOptions{});
  EXPECT_EQ(trajectory.kind, RecordingKind::kTrajectory);
  EXPECT_EQ(trajectory.observer_hz, FitOptions{}.trajectory_observer_hz.back());
  EXPECT_LT(MaxDifference(trajectory.simulated_position_rad,
                          FunctorPositions(f.trajectory, f.result, trajectory.observer_hz)),
            1e-15);
}

TEST(StaticMap, HoldsTheSweepPlateausAndTheFittedCurveInBothDirections) {
  const Fitted& f = Fit();
  const StaticMapView map = StaticMap({f.sweep, f.presliding}, f.result, FitOptions{});
  EXPECT_EQ(map.points.size(), ExtractSweepPoints(f.sweep).size());
  ASSERT_FALSE(map.curve.empty());
  const core::FrictionCoefficients<double> truth = f.joint.friction.Coefficients();
  for (const auto& [v, friction] : map.curve) {
    EXPECT_NEAR(friction, core::SteadyStateFriction(truth, v), 0.02) << v;
  }
  EXPECT_LT(map.curve.front().first, 0.0);
  EXPECT_GT(map.curve.back().first, 0.0);
}

TEST(ReplayRun, NeedsAUsableLuGreFit) {
  const Fitted& f = Fit();
  FitResult unusable = f.result;
  unusable.usable = false;
  EXPECT_THROW(ReplayRun(f.presliding, unusable, FitOptions{}), std::invalid_argument);
}

}  // namespace
}  // namespace stiction::identification
