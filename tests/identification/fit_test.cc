// Friction fits on seeded synthetic data from the nominal joint: parameter
// recovery (noise-free and with a 2^20 counts/rev encoder plus noise), the
// failure path of an unusable Ceres result, and the gradient of the functors.
#include "stiction/identification/fit.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "fit_test_support.h"
#include "stiction/config/config_files.h"
#include "stiction/core/errors.h"
#include "stiction/identification/cost_functors.h"
#include "stiction/identification/experiments.h"

namespace stiction::identification {
namespace {

using fit_test::Data;
using fit_test::Excite;
using fit_test::kConfig;
using fit_test::Nominal;
using fit_test::SameDiscretisation;

// Encoder noise σ used for the noisy cases [rad]: about a third of a count of
// the 2^20 counts/rev encoder (one count = 6.0e-6 rad).
constexpr double kNoiseStdRad = 2e-6;

double Estimate(const FitResult& r, const std::string& name) {
  const ParameterEstimate* p = r.Find(name);
  if (p == nullptr) throw std::runtime_error("no estimate " + name);
  return p->estimate;
}

void ExpectWithin(const FitResult& r, const std::string& name, double truth, double fraction) {
  EXPECT_NEAR(Estimate(r, name), truth, fraction * truth) << name;
}

void ExpectCovers(const FitResult& r, const std::string& name, double truth) {
  const ParameterEstimate* p = r.Find(name);
  ASSERT_NE(p, nullptr);
  ASSERT_TRUE(p->identifiable) << name;
  EXPECT_LE(std::abs(p->estimate - truth), 3.0 * p->standard_error)
      << name << " = " << p->estimate << " ± " << p->standard_error << ", truth " << truth;
}

TEST(FitFriction, RecoversNominalLuGreFromNoiseFreeData) {
  const core::JointParams joint = Nominal();
  const Data data = Excite(joint, 1);
  FitOptions options = SameDiscretisation();
  options.model = core::FrictionModelType::kLuGre;
  const FitResult r = FitFriction({data.sweep, data.presliding}, options);
  ASSERT_TRUE(r.usable) << r.failure;
  const core::FrictionParams& t = joint.friction;
  ExpectWithin(r, "coulomb_nm", t.coulomb_nm, 0.02);
  ExpectWithin(r, "static_nm", t.static_nm, 0.02);
  ExpectWithin(r, "sigma2_nm_s_rad", t.sigma2_nm_s_rad, 0.02);
  ExpectWithin(r, "stribeck_velocity_rad_s", t.stribeck_velocity_rad_s, 0.05);
  ExpectWithin(r, "sigma0_nm_rad", t.sigma0_nm_rad, 0.10);
  ExpectWithin(r, "sigma1_nm_s_rad", t.sigma1_nm_s_rad, 0.25);
  ExpectWithin(r, "inertia_kg_m2", joint.inertia_kg_m2, 0.05);
  ASSERT_EQ(r.stages.size(), 2u);
  for (const StageReport& s : r.stages) {
    EXPECT_TRUE(s.usable);
    EXPECT_TRUE(s.covariance_ok);
    EXPECT_TRUE(std::isfinite(s.aic));
  }
  EXPECT_EQ(r.friction.model, core::FrictionModelType::kLuGre);
  EXPECT_NO_THROW(r.friction.Validate());
}

TEST(FitFriction, StaticModelsFromTheSweepAndAicPrefersStribeck) {
  const core::JointParams joint = Nominal();
  const Data data = Excite(joint, 1);
  FitOptions stribeck;
  stribeck.model = core::FrictionModelType::kStribeck;
  const FitResult s = FitFriction({data.sweep}, stribeck);
  ASSERT_TRUE(s.usable) << s.failure;
  ExpectWithin(s, "coulomb_nm", 0.85, 0.02);
  ExpectWithin(s, "static_nm", 1.2, 0.02);
  ExpectWithin(s, "sigma2_nm_s_rad", 0.3, 0.02);
  ExpectWithin(s, "stribeck_velocity_rad_s", 0.01, 0.05);
  FitOptions coulomb;
  coulomb.model = core::FrictionModelType::kCoulombViscous;
  const FitResult c = FitFriction({data.sweep}, coulomb);
  ASSERT_TRUE(c.usable) << c.failure;
  EXPECT_EQ(c.parameters.size(), 6u);  // Fc, σ2, and C (given), K, G, L
  // Same sweep points, so AIC/BIC compare: the Stribeck curve is the truth.
  EXPECT_LT(s.stages[0].aic, c.stages[0].aic);
  EXPECT_LT(s.stages[0].bic, c.stages[0].bic);
}

TEST(FitFriction, RecoversNominalLuGreThroughAQuantisedNoisyEncoder) {
  core::JointParams joint = Nominal();
  joint.encoder.counts_per_rev = 1 << 20;
  joint.encoder.noise_std_rad = kNoiseStdRad;
  const Data data = Excite(joint, 7);
  const FitResult r = FitFriction({data.sweep, data.presliding}, SameDiscretisation());
  ASSERT_TRUE(r.usable) << r.failure;
  const core::FrictionParams& t = joint.friction;
  ExpectWithin(r, "coulomb_nm", t.coulomb_nm, 0.10);
  ExpectWithin(r, "static_nm", t.static_nm, 0.10);
  ExpectWithin(r, "sigma2_nm_s_rad", t.sigma2_nm_s_rad, 0.10);
  ExpectWithin(r, "stribeck_velocity_rad_s", t.stribeck_velocity_rad_s, 0.10);
  ExpectWithin(r, "sigma0_nm_rad", t.sigma0_nm_rad, 0.25);
  // Standard errors cover the truth within 3σ. vs is left out: in the noisy
  // sweep loop the velocity dither smooths the Stribeck dip into another
  // Stribeck curve (vs ~0.9 % high, Fs from the map ~0.8 % low), which the
  // map's covariance cannot show (its statistical error is ~0.04 %). The
  // refined fit below removes it.
  ExpectCovers(r, "coulomb_nm", t.coulomb_nm);
  ExpectCovers(r, "static_nm", t.static_nm);
  ExpectCovers(r, "sigma2_nm_s_rad", t.sigma2_nm_s_rad);
  ExpectCovers(r, "sigma0_nm_rad", t.sigma0_nm_rad);
  ExpectCovers(r, "sigma1_nm_s_rad", t.sigma1_nm_s_rad);
  ExpectCovers(r, "inertia_kg_m2", joint.inertia_kg_m2);
}

Recording TrajectoryRun(const core::JointParams& joint, std::uint64_t seed) {
  std::vector<core::LaneSample> samples;
  RunTrajectoryExperiment(joint, TrajectoryExperimentParams{}, seed,
                          [&](const core::LaneSample& s) { samples.push_back(s); });
  return RecordingFromSamples(samples, "trajectory");
}

// The whole-trajectory LuGre fit: static part from the sweep, σ0, σ1, M and
// Fs from the prediction error of the 30 s paper run (30 000 samples) under
// the PD loop, with no presliding data.
TEST(FitFriction, WholeTrajectoryRecoversLuGreDynamicsFromNoiseFreeData) {
  const core::JointParams joint = Nominal();
  const Data data = Excite(joint, 1);
  const Recording trajectory = TrajectoryRun(joint, 1);
  ASSERT_EQ(trajectory.size(), 30000u);
  const FitResult r = FitFriction({data.sweep, trajectory}, SameDiscretisation());
  ASSERT_TRUE(r.usable) << r.failure;
  const core::FrictionParams& t = joint.friction;
  ExpectWithin(r, "static_nm", t.static_nm, 0.02);
  ExpectWithin(r, "sigma0_nm_rad", t.sigma0_nm_rad, 0.02);
  ExpectWithin(r, "sigma1_nm_s_rad", t.sigma1_nm_s_rad, 0.02);
  ExpectWithin(r, "inertia_kg_m2", joint.inertia_kg_m2, 0.02);
  ASSERT_EQ(r.stages.size(), 2u);
  EXPECT_TRUE(r.stages[1].covariance_ok);
  EXPECT_NE(r.stages[1].data.find("prediction error (observer 100 → 40 → 20 Hz"), std::string::npos)
      << r.stages[1].data;
}

TEST(FitFriction, WholeTrajectoryThroughAQuantisedNoisyEncoder) {
  core::JointParams joint = Nominal();
  joint.encoder.counts_per_rev = 1 << 20;
  joint.encoder.noise_std_rad = kNoiseStdRad;
  const Data data = Excite(joint, 7);
  const FitResult r = FitFriction({data.sweep, TrajectoryRun(joint, 7)}, SameDiscretisation());
  ASSERT_TRUE(r.usable) << r.failure;
  const core::FrictionParams& t = joint.friction;
  ExpectWithin(r, "static_nm", t.static_nm, 0.10);
  ExpectWithin(r, "sigma0_nm_rad", t.sigma0_nm_rad, 0.25);
  ExpectWithin(r, "sigma1_nm_s_rad", t.sigma1_nm_s_rad, 0.25);
  ExpectWithin(r, "inertia_kg_m2", joint.inertia_kg_m2, 0.10);
  // Standard errors (white-residual formula) are reported; the encoder noise
  // enters the simulated state through the observer, so they are not
  // asserted to cover the truth here (see the presliding test for that).
  for (const char* name : {"static_nm", "sigma0_nm_rad", "sigma1_nm_s_rad", "inertia_kg_m2"}) {
    const ParameterEstimate* p = r.Find(name);
    ASSERT_NE(p, nullptr);
    EXPECT_TRUE(p->identifiable) << name;
  }
}

TEST(FitOptions, RejectsAnEmptyOrNegativeObserverSchedule) {
  FitOptions options;
  options.trajectory_observer_hz = {};
  EXPECT_THROW(options.Validate(), core::ValidationError);
  options.trajectory_observer_hz = {100.0, -1.0};
  EXPECT_THROW(options.Validate(), core::ValidationError);
}

// All seven LuGre parameters from the whole data (the sweep's estimate as the
// start, then the simulation error of the presliding run and the prediction
// error of the trajectory): through the quantised, noisy encoder every
// standard error covers the truth, vs included.
TEST(FitFriction, RefinedFromAllThreeExperimentsEveryStandardErrorCoversTheTruth) {
  core::JointParams joint = Nominal();
  joint.encoder.counts_per_rev = 1 << 20;
  joint.encoder.noise_std_rad = kNoiseStdRad;
  const Data data = Excite(joint, 7);
  FitOptions options = SameDiscretisation();
  options.refine_static_in_dynamic_stage = true;
  const FitResult r = FitFriction({data.sweep, data.presliding, TrajectoryRun(joint, 7)}, options);
  ASSERT_TRUE(r.usable) << r.failure;
  const core::FrictionParams& t = joint.friction;
  const std::pair<const char*, double> truth[] = {
      {"coulomb_nm", t.coulomb_nm},
      {"static_nm", t.static_nm},
      {"stribeck_velocity_rad_s", t.stribeck_velocity_rad_s},
      {"sigma2_nm_s_rad", t.sigma2_nm_s_rad},
      {"sigma0_nm_rad", t.sigma0_nm_rad},
      {"sigma1_nm_s_rad", t.sigma1_nm_s_rad},
      {"inertia_kg_m2", joint.inertia_kg_m2}};
  for (const auto& [name, value] : truth) {
    ExpectWithin(r, name, value, 0.10);
    ExpectCovers(r, name, value);
    EXPECT_EQ(r.Find(name)->stage, "dynamic") << name;
  }
  EXPECT_NE(r.stages[1].data.find("all static parameters refined"), std::string::npos);
}

TEST(FitFriction, AbortedSolveIsUnusableAndNeverWritten) {
  const Data data = Excite(Nominal(), 1);
  FitOptions options;
  int calls = 0;
  options.on_progress = [&calls](const FitProgress&) { return ++calls < 2; };
  const FitResult r = FitFriction({data.sweep, data.presliding}, options);
  EXPECT_FALSE(r.usable);
  EXPECT_NE(r.failure.find("not usable"), std::string::npos) << r.failure;
  EXPECT_NE(r.failure.find("USER_FAILURE"), std::string::npos) << r.failure;
  EXPECT_THROW(FittedYaml(r), std::invalid_argument);
}

TEST(FitFriction, OverflowingDataIsUnusable) {
  Data data = Excite(Nominal(), 1);
  for (double& t : data.sweep.applied_torque_nm) t *= 1e200;  // finite, but r² overflows
  FitOptions options;
  options.model = core::FrictionModelType::kStribeck;
  const FitResult r = FitFriction({data.sweep}, options);
  EXPECT_FALSE(r.usable);
  EXPECT_FALSE(r.failure.empty());
  EXPECT_THROW(FittedYaml(r), std::invalid_argument);
}

TEST(FitFriction, LuGreWithoutDynamicDataIsAConfigError) {
  const Data data = Excite(Nominal(), 1);
  try {
    FitFriction({data.sweep}, FitOptions{});
    FAIL() << "no error";
  } catch (const stiction::core::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("presliding or trajectory data"), std::string::npos);
  }
  try {
    FitFriction({data.presliding}, FitOptions{});
    FAIL() << "no error";
  } catch (const stiction::core::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("velocity-sweep plateaus"), std::string::npos);
  }
}

TEST(FitFriction, ClassifiesTheExperiments) {
  const Data data = Excite(Nominal(), 1);
  EXPECT_EQ(ClassifyRecording(data.sweep), RecordingKind::kVelocitySweep);
  EXPECT_EQ(ClassifyRecording(data.presliding), RecordingKind::kPresliding);
  std::vector<core::LaneSample> trajectory;
  TrajectoryExperimentParams p;
  p.duration_s = 2.0;
  RunTrajectoryExperiment(Nominal(), p, 1,
                          [&](const core::LaneSample& s) { trajectory.push_back(s); });
  EXPECT_EQ(ClassifyRecording(RecordingFromSamples(trajectory, "t")), RecordingKind::kTrajectory);
}

// The functors are autodiff; check them against central differences anyway.
TEST(CostFunctors, AutodiffMatchesNumericDifferences) {
  ceres::NumericDiffOptions numeric;
  // GradientChecker differentiates by Ridders' method; its default first step
  // (1 % of |x|) is 0.044 on ln vs and the extrapolation then misses by 1 %.
  numeric.ridders_relative_initial_step_size = 1e-4;
  {
    std::unique_ptr<ceres::CostFunction> cost(
        StribeckSweepResidual::Create(PlateauLoad{0.007, 0.4, 0.38}, 1.02));
    const std::vector<const ceres::Manifold*>* no_manifolds = nullptr;
    ceres::GradientChecker checker(cost.get(), no_manifolds, numeric);
    double log_static[4] = {std::log(0.8), std::log(0.3), std::log(0.012), std::log(0.25)};
    double joint[4] = {0.1, 5.0, 0.5, 0.2};
    const double* parameters[] = {log_static, joint};
    ceres::GradientChecker::ProbeResults results;
    EXPECT_TRUE(checker.Probe(parameters, 1e-6, &results)) << results.error_log;
  }
  {
    std::vector<double> torque;
    std::vector<double> position;
    // A slow ramp from rest (the velocity keeps its sign: |v| has no kink
    // for the numeric differences to straddle).
    for (int k = 0; k < 200; ++k) {
      torque.push_back(0.002 * k);
      position.push_back(1e-7 * k);
    }
    // Open loop (output error) and with the 100 Hz output-injection observer
    // of the trajectory fits (prediction error).
    for (const double observer_hz : {0.0, 100.0}) {
      std::unique_ptr<ceres::CostFunction> cost(LuGreSimulationResidual::Create(
          torque, position, std::vector<double>(200, 1e-3), 4, 1e-6, observer_hz));
      const std::vector<const ceres::Manifold*>* no_manifolds = nullptr;
      ceres::GradientChecker checker(cost.get(), no_manifolds, numeric);
      double log_static[4] = {std::log(0.85), std::log(0.35), std::log(0.01), std::log(0.3)};
      double log_dynamic[3] = {std::log(1500.0), std::log(1.5), std::log(0.02)};
      // C, K and G present: the plant's whole sub-step is differentiated (L
      // is differentiated at 0: a nonzero L is a torque step at t = 0, whose
      // bristle ringing reverses the velocity, a kink for the differences).
      double joint[4] = {0.1, 5.0, 0.5, 0.0};
      const double* parameters[] = {log_static, log_dynamic, joint};
      ceres::GradientChecker::ProbeResults results;
      // Entries span ~12 decades (∂θ/∂M is 1e-12 rad at the first samples), so
      // the relative tolerance is looser here (worst seen: 5.6e-3 on a 1e-12 entry).
      EXPECT_TRUE(checker.Probe(parameters, 1e-2, &results))
          << "observer " << observer_hz << " Hz: " << results.error_log;
    }
  }
}

}  // namespace
}  // namespace stiction::identification
