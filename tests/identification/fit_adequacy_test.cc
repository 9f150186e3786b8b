// identification::AssessFit: a stage's residual against the noise floor and
// the scale measured from the data (fit_adequacy.h), on synthetic presliding
// records whose noise and quantisation are known.
#include "stiction/identification/fit_adequacy.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "stiction/core/errors.h"

namespace stiction::identification {
namespace {

using ::testing::HasSubstr;

// A presliding record (no setpoint): θm = 1e-4·sin(2πt/2) rad at 1 kHz for
// 4 s, plus Gaussian reading noise σ, then quantised to q (0: not quantised).
Recording Presliding(double noise_std_rad, double quantum_rad) {
  Recording r;
  r.source = "synthetic";
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, noise_std_rad > 0.0 ? noise_std_rad : 1.0);
  for (int i = 0; i < 4000; ++i) {
    const double t = 1e-3 * i;
    double x = 1e-4 * std::sin(2.0 * M_PI * t / 2.0);
    if (noise_std_rad > 0.0) x += noise(rng);
    if (quantum_rad > 0.0) x = quantum_rad * std::round(x / quantum_rad);
    r.time_s.push_back(t);
    r.desired_position_rad.push_back(0.0);
    r.desired_velocity_rad_s.push_back(0.0);
    r.desired_acceleration_rad_s2.push_back(0.0);
    r.measured_position_rad.push_back(x);
    r.applied_torque_nm.push_back(0.1 * std::sin(2.0 * M_PI * t / 2.0));
  }
  return r;
}

FitResult DynamicFit(double residual_rms_rad) {
  FitResult result;
  result.usable = true;
  StageReport stage;
  stage.name = "dynamic";
  stage.residual_unit = "rad";
  stage.residual_rms = residual_rms_rad;
  result.stages.push_back(stage);
  return result;
}

TEST(FitAdequacy, ReadingNoiseIsTheDynamicFloor) {
  const std::vector<Recording> data = {Presliding(2e-6, 0.0)};
  const FitAdequacy a = AssessFit(DynamicFit(2.2e-6), data, FitOptions{});
  ASSERT_EQ(a.stages.size(), 1u);
  const StageAdequacy& s = a.stages.front();
  EXPECT_NEAR(s.noise_floor, 2e-6, 0.1e-6);  // σ from the second differences
  EXPECT_NEAR(s.scale, 1e-4 / std::sqrt(2.0), 0.05e-4);
  EXPECT_TRUE(s.explained) << s.verdict;
  EXPECT_THAT(s.verdict, HasSubstr("measurement noise"));
}

TEST(FitAdequacy, QuantisationIsTheFloorOfASlowQuantisedRecord) {
  const double q = 2.0 * M_PI / (1 << 20);
  const std::vector<Recording> data = {Presliding(0.0, q)};
  const FitAdequacy a = AssessFit(DynamicFit(1e-6), data, FitOptions{});
  EXPECT_NEAR(a.stages.front().noise_floor, q / std::sqrt(12.0), 0.05 * q);
  EXPECT_TRUE(a.explained) << a.stages.front().verdict;
}

TEST(FitAdequacy, ResidualAboveFloorAndScaleIsNotExplainedAndSaysSo) {
  const std::vector<Recording> data = {Presliding(2e-6, 0.0)};
  const FitAdequacy a = AssessFit(DynamicFit(2e-5), data, FitOptions{});  // 10× σ, 28 % of RMS
  EXPECT_FALSE(a.explained);
  EXPECT_THAT(FitAdequacyText(a, core::FrictionModelType::kLuGre),
              HasSubstr("the fitted lugre model does NOT explain the data (stage dynamic)"));
}

TEST(FitAdequacy, ResidualAboveFloorButSmallIsExplainedWithASystematicError) {
  const std::vector<Recording> data = {Presliding(0.0, 0.0)};             // noise-free: floor ~ 0
  const FitAdequacy a = AssessFit(DynamicFit(3e-7), data, FitOptions{});  // 0.4 % of the RMS
  EXPECT_TRUE(a.explained);
  EXPECT_THAT(a.stages.front().verdict, HasSubstr("a systematic error remains"));
}

TEST(FitAdequacy, BadOptionsAreRefusedNamingTheField) {
  AdequacyOptions options;
  options.min_noise_ratio = 0.5;
  try {
    AssessFit(DynamicFit(1e-6), {Presliding(0.0, 0.0)}, FitOptions{}, options);
    FAIL() << "no error";
  } catch (const core::ValidationError& e) {
    EXPECT_STREQ(e.what(), "min_noise_ratio = 0.5 must be finite and >= 1");
  }
  options = AdequacyOptions{};
  options.max_unexplained_fraction = 1.5;
  EXPECT_THROW(options.Validate(), core::ValidationError);
}

}  // namespace
}  // namespace stiction::identification
