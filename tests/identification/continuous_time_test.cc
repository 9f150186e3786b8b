// The fit estimates the continuous-time parameters: its integration is
// chosen for the data's rate (sub-steps of at most 50 µs, Richardson-
// extrapolated), refining it moves no estimate beyond its standard error,
// and data made at 200 sub-steps per servo period (close to the continuous
// plant a real joint is), not at the fit's own count, is recovered.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "fit_test_support.h"
#include "stiction/config/config_files.h"
#include "stiction/identification/experiments.h"
#include "stiction/identification/fit.h"

namespace stiction::identification {
namespace {

using fit_test::Data;
using fit_test::Excite;
using fit_test::ExpectFrictionAndInertiaRecovered;
using fit_test::Get;

// The nominal joint integrated in 200 sub-steps per 1 ms period (5 µs).
core::JointParams FineJoint() {
  core::JointParams joint = fit_test::Nominal();
  joint.integration_substeps = 200;
  return joint;
}

const char* const kDynamic[] = {"static_nm", "sigma0_nm_rad", "sigma1_nm_s_rad", "inertia_kg_m2"};

TEST(FitContinuousTime, TheIntegrationIsChosenForTheDataRate) {
  const Data data = Excite(FineJoint(), 1);
  const FitResult r = FitFriction({data.sweep, data.presliding}, FitOptions{});
  ASSERT_TRUE(r.usable) << r.failure;
  EXPECT_EQ(r.simulation_substeps, 20);  // 1 ms / 50 µs
  EXPECT_TRUE(r.richardson_extrapolation);
  EXPECT_NE(r.stages[1].data.find("20 and 40 sub-steps per sample, Richardson-extrapolated"),
            std::string::npos)
      << r.stages[1].data;
}

// Through a 2^20 counts/rev encoder with 2 µrad noise, where the standard
// errors mean something: doubling the sub-steps from the chosen count moves
// no estimate by more than one standard error. Without the extrapolation the
// same doubling moves σ1 by several (the integration still shows).
TEST(FitContinuousTime, RefiningTheIntegrationMovesNoEstimateBeyondItsError) {
  core::JointParams joint = FineJoint();
  joint.encoder.counts_per_rev = 1 << 20;
  joint.encoder.noise_std_rad = 2e-6;
  const Data data = Excite(joint, 7);
  FitOptions chosen;
  const FitResult a = FitFriction({data.sweep, data.presliding}, chosen);
  ASSERT_TRUE(a.usable) << a.failure;
  FitOptions refined;
  refined.simulation_substeps = 2 * a.simulation_substeps;
  const FitResult b = FitFriction({data.sweep, data.presliding}, refined);
  ASSERT_TRUE(b.usable) << b.failure;
  for (const char* name : kDynamic) {
    const ParameterEstimate& p = Get(a, name);
    ASSERT_TRUE(p.identifiable) << name;
    EXPECT_LT(std::abs(Get(b, name).estimate - p.estimate), p.standard_error)
        << name << ": " << p.estimate << " ± " << p.standard_error << " at "
        << a.simulation_substeps << " sub-steps, " << Get(b, name).estimate << " at "
        << b.simulation_substeps;
  }
  // The plain integration at the same count has not converged.
  FitOptions plain = chosen;
  plain.richardson_extrapolation = false;
  plain.simulation_substeps = a.simulation_substeps;
  FitOptions plain_refined = plain;
  plain_refined.simulation_substeps = 2 * a.simulation_substeps;
  const FitResult c = FitFriction({data.sweep, data.presliding}, plain);
  const FitResult d = FitFriction({data.sweep, data.presliding}, plain_refined);
  ASSERT_TRUE(c.usable && d.usable);
  const ParameterEstimate& s1 = Get(c, "sigma1_nm_s_rad");
  EXPECT_GT(std::abs(Get(d, "sigma1_nm_s_rad").estimate - s1.estimate), 3.0 * s1.standard_error);
}

// Noise-free data made at 200 sub-steps, fitted with the default integration:
// within the nominal fit's tolerances (fit_test.cc) and σ1, the parameter the
// numerical damping biases (−8 % at the former fixed 10 sub-steps), within
// 0.5 %.
TEST(FitContinuousTime, RecoversDataMadeAt200Substeps) {
  const core::JointParams joint = FineJoint();
  const Data data = Excite(joint, 1);
  const FitResult r = FitFriction({data.sweep, data.presliding}, FitOptions{});
  ASSERT_TRUE(r.usable) << r.failure;
  ExpectFrictionAndInertiaRecovered(r, joint, 0.005);
  // The former fixed integration, for contrast: σ1 is biased by the
  // fit's own numerical damping.
  const FitResult f = FitFriction({data.sweep, data.presliding}, fit_test::SameDiscretisation());
  ASSERT_TRUE(f.usable) << f.failure;
  EXPECT_LT(Get(f, "sigma1_nm_s_rad").estimate, 0.95 * joint.friction.sigma1_nm_s_rad);
}

}  // namespace
}  // namespace stiction::identification
