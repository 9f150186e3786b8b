// PD plus Coulomb feedforward: its law, its bad-input handling, its config
// file, and what it buys on the paper's trajectory in closed loop.
#include "stiction/core/pd_coulomb.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include "stiction/config/config_files.h"
#include "stiction/core/errors.h"
#include "stiction/core/scenario.h"

namespace stiction::core {
namespace {

using ::testing::HasSubstr;

const std::string kConfig = STICTION_CONFIG_DIR;

PdCoulombParams Params(double coulomb_nm, double smoothing_rad_s) {
  PdCoulombParams p;
  p.coulomb_nm = coulomb_nm;
  p.velocity_smoothing_rad_s = smoothing_rad_s;
  return p;
}

ControlInput Input(double desired_rad, double desired_velocity_rad_s, double measured_rad) {
  ControlInput in;
  in.desired.position_rad = desired_rad;
  in.desired.velocity_rad_s = desired_velocity_rad_s;
  in.measured_position_rad = measured_rad;
  return in;
}

TEST(PdCoulomb, IsThePdLawPlusCoulombTorqueInTheDirectionOfTheDesiredVelocity) {
  PdCoulombCompensator with(Params(0.8, 0.002));
  PdCompensator pd(FeedbackParams{});
  const double ts = 0.001;
  // θd moving at ±0.05 rad/s (25 ε): the feedforward is ±0.8·tanh(25).
  const double desired[] = {0.0, 5e-5, 1e-4, 1.5e-4, 1e-4, 5e-5};
  const double velocity[] = {0.05, 0.05, 0.05, -0.05, -0.05, -0.05};
  const double measured[] = {0.0, 1e-5, 3e-5, 8e-5, 9e-5, 7e-5};
  for (int k = 0; k < 6; ++k) {
    const ControlInput in = Input(desired[k], velocity[k], measured[k]);
    const ControlOutput a = with.Update(in, ts);
    const ControlOutput b = pd.Update(in, ts);
    const double feedforward = 0.8 * std::tanh(velocity[k] / 0.002);
    EXPECT_DOUBLE_EQ(a.friction_estimate_nm, feedforward) << "k = " << k;
    EXPECT_DOUBLE_EQ(a.torque_nm, b.torque_nm + feedforward) << "k = " << k;
    EXPECT_DOUBLE_EQ(a.filtered_error_rad_s, b.filtered_error_rad_s);
    EXPECT_TRUE(std::isnan(a.weight_norm));
  }
  // At rest (θ̇d = 0) there is no feedforward: no torque step at standstill.
  EXPECT_DOUBLE_EQ(with.Update(Input(7e-5, 0.0, 7e-5), ts).friction_estimate_nm, 0.0);
}

TEST(PdCoulomb, RejectsANonFiniteInputAndHoldsItsTorque) {
  PdCoulombCompensator c(Params(0.8, 0.002));
  const ControlOutput good = c.Update(Input(1e-3, 0.01, 0.0), 0.001);
  const ControlOutput held =
      c.Update(Input(1e-3, std::numeric_limits<double>::quiet_NaN(), 0.0), 0.001);
  EXPECT_TRUE(held.input_rejected);
  EXPECT_DOUBLE_EQ(held.torque_nm, good.torque_nm);
  EXPECT_EQ(c.rejected_inputs(), 1u);
  c.Reset();
  EXPECT_EQ(c.rejected_inputs(), 0u);
}

TEST(PdCoulomb, ValidatesItsParameters) {
  EXPECT_THROW(PdCoulombCompensator(Params(-0.1, 0.002)), ValidationError);
  try {
    PdCoulombCompensator c(Params(0.8, 0.0));
    FAIL() << "a zero smoothing velocity was accepted";
  } catch (const ValidationError& e) {
    EXPECT_STREQ(e.what(), "velocity_smoothing_rad_s = 0 must be > 0");
  }
}

class PdCoulombConfig : public ::testing::Test {
 protected:
  std::string Write(const std::string& text) {
    const std::string path = dir_ + "/pd_coulomb.yaml";
    std::ofstream(path) << text;
    return path;
  }
  void SetUp() override { std::filesystem::create_directories(dir_); }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string dir_ = std::filesystem::temp_directory_path().string() + "/stiction_pd_coulomb_" +
                     std::to_string(::getpid());
};

TEST_F(PdCoulombConfig, ShippedFileIsTheRegisteredKind) {
  const CompensatorParams p =
      config::LoadCompensatorFile(kConfig + "/compensators/pd_coulomb.yaml");
  EXPECT_EQ(p.type, "pd-coulomb");
  EXPECT_DOUBLE_EQ(p.Get<PdCoulombCompensator>().coulomb_nm, 0.85);
  EXPECT_DOUBLE_EQ(p.Get<PdCoulombCompensator>().feedback.kv_nm_s_rad, 40.0);
  EXPECT_STREQ(MakeCompensator(p)->type(), "pd-coulomb");
  EXPECT_EQ(p.Find<PdCompensator>(), nullptr);
}

TEST_F(PdCoulombConfig, BadValuesAreNamedWithTheirLine) {
  const std::string head = "type: pd-coulomb\nfeedback: {lambda_per_s: 5.0, kv_nm_s_rad: 40.0}\n";
  try {
    config::LoadCompensatorFile(Write(head + "coulomb_nm: -0.2\n"));
    FAIL() << "a negative Coulomb torque was accepted";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("pd_coulomb.yaml:3: coulomb_nm = -0.2 must be >= 0"));
  }
  try {
    config::LoadCompensatorFile(Write(head + "coulomb_nm: 0.8\nviscous_nm_s_rad: 0.1\n"));
    FAIL() << "an unknown key was accepted";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("pd_coulomb.yaml:4: unknown key viscous_nm_s_rad"));
  }
  try {
    config::LoadCompensatorFile(Write(head));
    FAIL() << "a missing Coulomb torque was accepted";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("missing required key coulomb_nm"));
  }
}

// On the paper's trajectory and joint (θd = 0.05 sin(2πt/6), Fc 0.85 N·m):
// the feedforward cancels most of the Coulomb part of every reversal, so the
// peak error falls several-fold at no more torque than pd's. It cannot cancel
// the break-away (Fs − Fc = 0.35 N·m) nor the Stribeck dip.
TEST(PdCoulombClosedLoop, CutsThePaperTrajectorysPdErrorAtLeastThreeTimes) {
  ScenarioParams s;
  s.name = "pd-coulomb";
  s.servo_period_s = 0.001;
  s.duration_s = 18.0;
  s.joint = config::LoadJointFile(kConfig + "/joints/nominal.yaml");
  s.trajectory.type = TrajectoryType::kSine;
  s.trajectory.amplitude_rad = 0.05;
  s.trajectory.period_s = 6.0;
  LaneSpec pd{"pd", config::LoadCompensatorFile(kConfig + "/compensators/pd.yaml")};
  LaneSpec with{"pd-coulomb",
                config::LoadCompensatorFile(kConfig + "/compensators/pd_coulomb.yaml")};
  s.lanes = {pd, with};
  InheritScenarioJointAndTrajectory(s);
  const LaneMetrics a = RunLane(s, s.lanes[0]).metrics;
  const LaneMetrics b = RunLane(s, s.lanes[1]).metrics;
  EXPECT_GE(a.peak_error_rad / b.peak_error_rad, 3.0)
      << "pd " << a.peak_error_rad << " rad, pd-coulomb " << b.peak_error_rad << " rad";
  EXPECT_LE(b.peak_torque_nm, 1.1 * a.peak_torque_nm);
  EXPECT_EQ(b.rejected_inputs, 0u);
}

}  // namespace
}  // namespace stiction::core
