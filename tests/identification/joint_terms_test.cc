// Joints with terms outside friction (gravity, viscous C, stiffness K, a
// constant load) identified with the nominal joint's tolerances: the fit
// simulates the plant's own sub-step (core::JointServoPeriod) with C, K, G and
// L in it, and fits K, G and L from the sweep's plateau balance.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "fit_test_support.h"
#include "stiction/config/config_files.h"
#include "stiction/core/errors.h"
#include "stiction/identification/experiments.h"
#include "stiction/identification/fit.h"

namespace stiction::identification {
namespace {

using fit_test::Data;
using fit_test::ExpectFrictionAndInertiaRecovered;
using fit_test::Get;
using fit_test::Nominal;
using fit_test::SameDiscretisation;

// The shipped sweep and presliding experiments on `joint` under a constant
// load torque (the scenario's load, as `stiction excite` runs it).
Data Excite(const core::JointParams& joint, double load_nm, std::uint64_t seed) {
  Data data;
  for (const bool sweep : {true, false}) {
    core::ScenarioParams scenario = sweep
                                        ? VelocitySweepScenario(joint, VelocitySweepParams{}, seed)
                                        : PreslidingScenario(joint, PreslidingParams{}, seed);
    scenario.load.constant_nm = load_nm;
    std::vector<core::LaneSample> samples;
    RunExperiment(scenario, [&](const core::LaneSample& s) { samples.push_back(s); });
    (sweep ? data.sweep : data.presliding) =
        RecordingFromSamples(samples, sweep ? "sweep" : "presliding");
  }
  return data;
}

// The nominal joint's tolerances (fit_test.cc,
// RecoversNominalLuGreFromNoiseFreeData).
void ExpectNominalFrictionAndInertia(const FitResult& r, const core::JointParams& joint) {
  ASSERT_TRUE(r.usable) << r.failure;
  ExpectFrictionAndInertiaRecovered(r, joint, 0.25);
  for (const StageReport& s : r.stages) EXPECT_TRUE(s.covariance_ok) << s.name;
}

// A term the joint has: fitted within 1 % and identifiable. One it has not:
// found negligible in the sweep and held at exactly 0.
void ExpectTerm(const FitResult& r, const std::string& name, double truth) {
  const ParameterEstimate& p = Get(r, name);
  if (truth == 0.0) {
    EXPECT_EQ(p.stage, "negligible") << name << " = " << p.estimate;
    EXPECT_EQ(p.estimate, 0.0) << name;
    return;
  }
  EXPECT_NEAR(p.estimate, truth, 0.01 * std::abs(truth)) << name;
  EXPECT_TRUE(p.identifiable) << name;
  EXPECT_EQ(p.stage, "static") << name;
  EXPECT_GT(p.standard_error, 0.0) << name;
}

TEST(FitJointTerms, NominalJointHasNoJointTerms) {
  const core::JointParams joint = Nominal();
  const Data data = Excite(joint, 0.0, 1);
  const FitResult r = FitFriction({data.sweep, data.presliding}, SameDiscretisation());
  ExpectNominalFrictionAndInertia(r, joint);
  ExpectTerm(r, "stiffness_nm_rad", 0.0);
  ExpectTerm(r, "gravity_nm", 0.0);
  ExpectTerm(r, "load_nm", 0.0);
  EXPECT_EQ(Get(r, "viscous_nm_s_rad").stage, "given");
}

TEST(FitJointTerms, JointWithGravity) {
  core::JointParams joint = Nominal();
  joint.gravity_nm = 0.5;
  const Data data = Excite(joint, 0.0, 1);
  const FitResult r = FitFriction({data.sweep, data.presliding}, SameDiscretisation());
  ExpectNominalFrictionAndInertia(r, joint);
  ExpectTerm(r, "gravity_nm", 0.5);
  ExpectTerm(r, "stiffness_nm_rad", 0.0);
  ExpectTerm(r, "load_nm", 0.0);
}

TEST(FitJointTerms, JointWithStiffness) {
  core::JointParams joint = Nominal();
  joint.stiffness_nm_rad = 5.0;
  const Data data = Excite(joint, 0.0, 1);
  const FitResult r = FitFriction({data.sweep, data.presliding}, SameDiscretisation());
  ExpectNominalFrictionAndInertia(r, joint);
  ExpectTerm(r, "stiffness_nm_rad", 5.0);
  ExpectTerm(r, "gravity_nm", 0.0);
}

TEST(FitJointTerms, JointUnderAConstantLoad) {
  const core::JointParams joint = Nominal();
  const Data data = Excite(joint, 0.2, 1);
  const FitResult r = FitFriction({data.sweep, data.presliding}, SameDiscretisation());
  ExpectNominalFrictionAndInertia(r, joint);
  ExpectTerm(r, "load_nm", 0.2);
  ExpectTerm(r, "gravity_nm", 0.0);
}

// C·θ̇ and σ2·θ̇ are one torque: with C given, σ2 is the friction's own; with
// C held at 0 the estimate is σ2 + C, and the report says so.
TEST(FitJointTerms, JointWithViscousDamping) {
  core::JointParams joint = Nominal();
  joint.viscous_nm_s_rad = 0.1;
  const Data data = Excite(joint, 0.0, 1);
  FitOptions given = SameDiscretisation();
  given.viscous_nm_s_rad = 0.1;
  const FitResult r = FitFriction({data.sweep, data.presliding}, given);
  ExpectNominalFrictionAndInertia(r, joint);
  EXPECT_EQ(Get(r, "viscous_nm_s_rad").estimate, 0.1);
  EXPECT_EQ(Get(r, "viscous_nm_s_rad").stage, "given");
  EXPECT_EQ(FitSummaryTable(r).find("sigma2 + C"), std::string::npos);

  const FitResult total = FitFriction({data.sweep, data.presliding}, SameDiscretisation());
  ASSERT_TRUE(total.usable) << total.failure;
  EXPECT_NEAR(Get(total, "sigma2_nm_s_rad").estimate, 0.4, 0.02 * 0.4);
  EXPECT_NE(FitSummaryTable(total).find("sigma2_nm_s_rad is the total viscous damping sigma2 + C"),
            std::string::npos);
  EXPECT_NE(FittedYaml(total).find("sigma2 + C"), std::string::npos);
}

TEST(FitJointTerms, GivenTermsAreHeld) {
  core::JointParams joint = Nominal();
  joint.stiffness_nm_rad = 5.0;
  const Data data = Excite(joint, 0.0, 1);
  FitOptions options = SameDiscretisation();
  options.known_stiffness_nm_rad = 5.0;
  options.known_gravity_nm = 0.0;
  options.known_load_nm = 0.0;
  const FitResult r = FitFriction({data.sweep, data.presliding}, options);
  ExpectNominalFrictionAndInertia(r, joint);
  for (const char* name : {"stiffness_nm_rad", "gravity_nm", "load_nm"}) {
    EXPECT_EQ(Get(r, name).stage, "given") << name;
  }
  EXPECT_EQ(Get(r, "stiffness_nm_rad").estimate, 5.0);
  // A wrong given stiffness biases the friction: the terms matter.
  options.known_stiffness_nm_rad = 0.0;
  const FitResult wrong = FitFriction({data.sweep, data.presliding}, options);
  EXPECT_FALSE(wrong.usable && std::abs(Get(wrong, "coulomb_nm").estimate - 0.85) < 0.02 * 0.85 &&
               std::abs(Get(wrong, "sigma2_nm_s_rad").estimate - 0.3) < 0.02 * 0.3);
}

TEST(FitOptions, RejectsANegativeGivenStiffnessOrViscousDamping) {
  FitOptions options;
  options.known_stiffness_nm_rad = -1.0;
  EXPECT_THROW(options.Validate(), core::ValidationError);
  options.known_stiffness_nm_rad.reset();
  options.viscous_nm_s_rad = -0.1;
  EXPECT_THROW(options.Validate(), core::ValidationError);
}

}  // namespace
}  // namespace stiction::identification
