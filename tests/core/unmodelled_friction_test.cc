// The simulated joint's friction beyond the fitted models
// (unmodelled_friction.h), on the mismatch joints of config/joints/: each
// behaviour measured the way a bench would measure it, and the strict reader's
// messages for bad values.
#include "stiction/core/unmodelled_friction.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "stiction/core/config.h"
#include "stiction/core/errors.h"
#include "stiction/core/joint.h"

namespace stiction::core {
namespace {

const std::string kConfig = STICTION_CONFIG_DIR;
constexpr double kServoPeriodS = 1e-3;

// The torque [N·m] at which the joint, at rest, breaks away (|θ̇| first
// exceeds `moving_rad_s`) under a slow torque ramp of `rate_nm_s` (negative:
// the negative direction).
double BreakAwayTorque(const JointParams& joint, double rate_nm_s, double moving_rad_s = 2e-3) {
  JointPlant plant(joint, LoadParams{}, {}, 1);
  for (int k = 1; k < 100000; ++k) {
    const double torque = rate_nm_s * k * kServoPeriodS;
    plant.Step(torque, kServoPeriodS);
    if (std::abs(plant.state().velocity_rad_s) > moving_rad_s) return torque;
  }
  ADD_FAILURE() << "never broke away";
  return 0.0;
}

// Friction [N·m] after 1 s at a held velocity.
double SlidingFriction(const JointParams& joint, double velocity_rad_s) {
  std::unique_ptr<FrictionModel> model =
      MakeJointFrictionModel(joint.friction, joint.unmodelled_friction);
  double friction = 0.0;
  for (int k = 0; k < 10000; ++k) friction = model->StepAtVelocity(velocity_rad_s, 1e-4);
  return friction;
}

// The ConfigError message of loading `text` as a joint file ("" if it loads).
std::string JointFileError(const std::string& text) {
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() /
      ("stiction_unmodelled_" + std::to_string(::getpid()) + ".yaml");
  std::ofstream(path) << text;
  std::string message;
  try {
    LoadJointFile(path.string());
  } catch (const ConfigError& e) {
    message = e.what();
  }
  std::filesystem::remove(path);
  return message;
}

const char* const kJointHead =
    "inertia_kg_m2: 0.02\n"
    "torque_limit_nm: 10.0\n"
    "friction:\n"
    "  model: lugre\n"
    "  sigma0_nm_rad: 2000.0\n"
    "  sigma1_nm_s_rad: 2.0\n"
    "  sigma2_nm_s_rad: 0.3\n"
    "  coulomb_nm: 0.85\n"
    "  static_nm: 1.2\n"
    "  stribeck_velocity_rad_s: 0.01\n";

TEST(AsymmetricFriction, BreakAwayLevelDiffersByDirection) {
  const JointParams joint = LoadJointFile(kConfig + "/joints/asymmetric.yaml");
  ASSERT_TRUE(joint.unmodelled_friction.negative_direction);
  const double positive = BreakAwayTorque(joint, 0.5);
  const double negative = BreakAwayTorque(joint, -0.5);
  // Each direction breaks away as a symmetric LuGre joint with that
  // direction's levels does (a slow ramp breaks LuGre away somewhat below Fs:
  // the bristles creep).
  const JointParams nominal = LoadJointFile(kConfig + "/joints/nominal.yaml");
  JointParams negative_levels = nominal;
  negative_levels.friction.coulomb_nm = 0.68;
  negative_levels.friction.static_nm = 0.90;
  negative_levels.friction.stribeck_velocity_rad_s = 0.015;
  EXPECT_NEAR(positive, BreakAwayTorque(nominal, 0.5), 1e-3);
  EXPECT_NEAR(negative, BreakAwayTorque(negative_levels, -0.5), 1e-3);
  EXPECT_NEAR(-negative, BreakAwayTorque(negative_levels, 0.5), 1e-3);
  // The directions differ by about Fs+ − Fs− = 0.3 N·m less the creep.
  EXPECT_GT(positive + negative, 0.2);
  // The nominal joint is symmetric under the same ramps.
  EXPECT_NEAR(BreakAwayTorque(nominal, 0.5), -BreakAwayTorque(nominal, -0.5), 1e-3);
}

TEST(AsymmetricFriction, SlidingLevelIsEachDirectionsCoulombPlusViscous) {
  const JointParams joint = LoadJointFile(kConfig + "/joints/asymmetric.yaml");
  EXPECT_NEAR(SlidingFriction(joint, 0.2), 0.85 + 0.3 * 0.2, 1e-6);
  EXPECT_NEAR(SlidingFriction(joint, -0.2), -(0.68 + 0.3 * 0.2), 1e-6);
  // At the Stribeck velocity of each direction g is Fc + (Fs − Fc)/e.
  EXPECT_NEAR(SlidingFriction(joint, -0.015),
              -(0.68 + (0.90 - 0.68) * std::exp(-1.0) + 0.3 * 0.015), 1e-6);
}

TEST(AsymmetricFriction, BadLevelsNameTheFileAndField) {
  EXPECT_NE(JointFileError(std::string(kJointHead) +
                           "  negative_direction: {coulomb_nm: 0.7, static_nm: 0.5, "
                           "stribeck_velocity_rad_s: 0.01}\n")
                .find(":11: friction.negative_direction.static_nm = 0.5 must be >= "
                      "friction.negative_direction.coulomb_nm = 0.7"),
            std::string::npos);
  EXPECT_NE(JointFileError(std::string(kJointHead) +
                           "  negative_direction: {coulomb_nm: 0.7, static_nm: 0.9}\n")
                .find("friction.negative_direction.stribeck_velocity_rad_s"),
            std::string::npos);
  std::string stribeck = kJointHead;
  stribeck.replace(stribeck.find("lugre"), 5, "stribeck");
  stribeck.replace(stribeck.find("  sigma0"),
                   std::string("  sigma0_nm_rad: 2000.0\n  sigma1_nm_s_rad: 2.0\n").size(), "");
  EXPECT_NE(JointFileError(stribeck + "  negative_direction: {coulomb_nm: 0.7, static_nm: 0.9, "
                                      "stribeck_velocity_rad_s: 0.01}\n")
                .find("friction.negative_direction needs friction model lugre, not stribeck"),
            std::string::npos);
  EXPECT_EQ(JointFileError(std::string(kJointHead)), "");
}

}  // namespace
}  // namespace stiction::core
