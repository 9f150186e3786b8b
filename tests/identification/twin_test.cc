// The digital twin's joint file: loads as a joint, carries the fit's friction
// and inertia, and refuses what it cannot write.
#include "stiction/identification/twin.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "stiction/core/config.h"
#include "stiction/core/errors.h"
#include "stiction/identification/experiments.h"

namespace stiction::identification {
namespace {

const std::string kConfig = STICTION_CONFIG_DIR;

struct Data {
  Recording sweep;
  Recording presliding;
};

const Data& Nominal() {
  static const Data* data = [] {
    const core::JointParams joint = core::LoadJointFile(kConfig + "/joints/nominal.yaml");
    std::vector<core::LaneSample> sweep;
    std::vector<core::LaneSample> presliding;
    VelocitySweepParams sweep_params;
    sweep_params.profile.min_speed_rad_s = 3e-3;
    RunVelocitySweep(joint, sweep_params, 1,
                     [&](const core::LaneSample& s) { sweep.push_back(s); });
    RunPresliding(joint, PreslidingParams{}, 1,
                  [&](const core::LaneSample& s) { presliding.push_back(s); });
    return new Data{RecordingFromSamples(sweep, "sweep"),
                    RecordingFromSamples(presliding, "presliding")};
  }();
  return *data;
}

core::JointParams Load(const std::string& yaml) {
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("stiction_twin_test_" + std::to_string(::getpid()) + ".yaml"))
                               .string();
  {
    std::ofstream out(path);
    out << yaml;
  }
  const core::JointParams joint = core::LoadJointFile(path);
  std::filesystem::remove(path);
  return joint;
}

std::string Error(const FitResult& result, const TwinOptions& options) {
  try {
    TwinJointYaml(result, options);
  } catch (const core::ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(TwinJointYaml, IsAJointFileWithTheFittedFrictionAndInertia) {
  const FitResult fit = FitFriction({Nominal().sweep, Nominal().presliding}, FitOptions{});
  ASSERT_TRUE(fit.usable) << fit.failure;
  TwinOptions options;
  options.torque_limit_nm = 4.0;
  options.counts_per_rev = 4096;
  const core::JointParams twin = Load(TwinJointYaml(fit, options));
  EXPECT_NEAR(twin.inertia_kg_m2, fit.Find("inertia_kg_m2")->estimate, 1e-11);  // %.10g
  EXPECT_NEAR(twin.friction.sigma1_nm_s_rad, fit.friction.sigma1_nm_s_rad, 1e-9);
  EXPECT_NEAR(twin.friction.stribeck_velocity_rad_s, fit.friction.stribeck_velocity_rad_s,
              1e-9 * fit.friction.stribeck_velocity_rad_s);  // %.10g
  EXPECT_EQ(twin.friction.model, core::FrictionModelType::kLuGre);
  EXPECT_EQ(twin.torque_limit_nm, 4.0);
  EXPECT_EQ(twin.encoder.counts_per_rev, 4096);
  EXPECT_EQ(twin.viscous_nm_s_rad, 0.0);
  EXPECT_EQ(twin.gravity_nm, 0.0);
}

TEST(TwinJointYaml, AStaticFitNeedsAGivenInertiaAndEveryTwinATorqueLimit) {
  FitOptions stribeck;
  stribeck.model = core::FrictionModelType::kStribeck;
  const FitResult fit = FitFriction({Nominal().sweep}, stribeck);
  ASSERT_TRUE(fit.usable) << fit.failure;
  TwinOptions options;
  options.torque_limit_nm = 4.0;
  EXPECT_EQ(Error(fit, options),
            "--joint-out needs the inertia: fit lugre (with presliding or trajectory data) or "
            "give --inertia-kg-m2");
  options.inertia_kg_m2 = 0.03;
  const core::JointParams twin = Load(TwinJointYaml(fit, options));
  EXPECT_EQ(twin.inertia_kg_m2, 0.03);
  EXPECT_EQ(twin.friction.model, core::FrictionModelType::kStribeck);
  options.torque_limit_nm = 0.0;
  EXPECT_EQ(Error(fit, options),
            "--joint-out needs the drive's torque limit: give --torque-limit-nm");
  FitResult unusable = fit;
  unusable.usable = false;
  unusable.failure = "absurd estimate";
  options.torque_limit_nm = 4.0;
  EXPECT_EQ(Error(unusable, options), "--joint-out: the fit is not usable: absurd estimate");
}

}  // namespace
}  // namespace stiction::identification
