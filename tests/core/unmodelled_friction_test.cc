// The simulated joint's friction beyond the fitted models
// (unmodelled_friction.h), on the mismatch joints of config/joints/: each
// behaviour measured the way a bench would measure it, and the strict reader's
// messages for bad values.
#include "stiction/core/unmodelled_friction.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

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

// Friction [N·m] of the plant held near `velocity_rad_s` by a stiff velocity
// loop, sampled every servo period with the position, after 1 s of settling.
struct RippleSample {
  double position_rad;
  double friction_nm;
};
std::vector<RippleSample> FrictionAtConstantVelocity(const JointParams& joint,
                                                     double velocity_rad_s, double duration_s) {
  JointPlant plant(joint, LoadParams{}, {}, 1);
  std::vector<RippleSample> samples;
  const int steps = static_cast<int>(duration_s / kServoPeriodS);
  for (int k = 0; k < steps; ++k) {
    const JointState& s = plant.state();
    // Feedforward of the friction last seen plus velocity feedback: |v − v_ref| stays small.
    plant.Step(s.friction_nm + 20.0 * (velocity_rad_s - s.velocity_rad_s), kServoPeriodS);
    if (k * kServoPeriodS >= 1.0) samples.push_back({s.position_rad, s.friction_nm});
  }
  return samples;
}

TEST(FrictionRipple, FrictionRepeatsWithTheMeshPeriodInPosition) {
  const JointParams joint = LoadJointFile(kConfig + "/joints/ripple.yaml");
  ASSERT_TRUE(joint.unmodelled_friction.ripple);
  const FrictionRipple& ripple = *joint.unmodelled_friction.ripple;
  const double velocity = 0.2;  // 40 vs: g(v) = Fc to 1e-16
  const std::vector<RippleSample> samples = FrictionAtConstantVelocity(joint, velocity, 4.0);
  ASSERT_GT(samples.size(), 2000u);
  double max_error = 0.0;
  double lowest = 1e9;
  double highest = -1e9;
  for (const RippleSample& s : samples) {
    // Sliding: F = ρ(θ)·Fc + σ2·v, up to the bristles' lag behind ρ.
    const double expected = ripple.Scale(s.position_rad) * 0.85 + 0.3 * velocity;
    max_error = std::max(max_error, std::abs(s.friction_nm - expected));
    lowest = std::min(lowest, s.friction_nm);
    highest = std::max(highest, s.friction_nm);
  }
  EXPECT_LT(max_error, 0.02);
  // Peak to peak about (max ρ − min ρ)·Fc: the ripple is really there.
  EXPECT_GT(highest - lowest, 0.3 * 0.85);
  // F over θ has its fundamental at the mesh period 2π/n: project F − mean
  // on cos/sin of m·θ over the whole mesh periods covered, m = n, 2n, 1.5n.
  const double n = ripple.mesh_order;
  const double mesh_period_rad = 2.0 * M_PI / n;
  const double span_rad =
      std::floor((samples.back().position_rad - samples.front().position_rad) / mesh_period_rad) *
      mesh_period_rad;
  ASSERT_GE(span_rad, 2.0 * mesh_period_rad);
  std::vector<RippleSample> whole;
  double mean = 0.0;
  for (const RippleSample& x : samples) {
    if (x.position_rad - samples.front().position_rad >= span_rad) break;
    whole.push_back(x);
    mean += x.friction_nm;
  }
  mean /= static_cast<double>(whole.size());
  const auto amplitude_at = [&](double m) {
    double c = 0.0;
    double s = 0.0;
    for (const RippleSample& x : whole) {
      c += (x.friction_nm - mean) * std::cos(m * x.position_rad);
      s += (x.friction_nm - mean) * std::sin(m * x.position_rad);
    }
    return 2.0 * std::hypot(c, s) / static_cast<double>(whole.size());
  };
  EXPECT_NEAR(amplitude_at(n), 0.15 * 0.85, 0.01);
  EXPECT_NEAR(amplitude_at(2.0 * n), 0.05 * 0.85, 0.01);
  EXPECT_LT(amplitude_at(1.5 * n), 0.01);
}

TEST(FrictionRipple, BreakAwayLevelFollowsThePosition) {
  JointParams joint = LoadJointFile(kConfig + "/joints/ripple.yaml");
  const FrictionRipple ripple = *joint.unmodelled_friction.ripple;
  // The plant starts at θ = 0, where ρ = 1 + 0.15 + 0.05 cos 0.7: it breaks
  // away at ρ(0) times the nominal joint's level under the same ramp (and
  // creeps only a hundredth of a mesh period before it does).
  const double rho0 = ripple.Scale(0.0);
  const JointParams nominal = LoadJointFile(kConfig + "/joints/nominal.yaml");
  EXPECT_NEAR(BreakAwayTorque(joint, 0.5), rho0 * BreakAwayTorque(nominal, 0.5), 0.02);
  // With the fundamental's phase shifted by π (as if started half a mesh
  // period on), ρ(0) = 1 − 0.15 + 0.05 cos 0.7 and the joint breaks away lower.
  joint.unmodelled_friction.ripple->harmonics[0].phase_rad = M_PI;
  const double rho_shifted = joint.unmodelled_friction.ripple->Scale(0.0);
  EXPECT_NEAR(BreakAwayTorque(joint, 0.5), rho_shifted * BreakAwayTorque(nominal, 0.5), 0.02);
  EXPECT_LT(rho_shifted, rho0 - 0.25);
}

TEST(FrictionRipple, BadValuesNameTheFileAndField) {
  const std::string head = kJointHead;
  EXPECT_NE(
      JointFileError(head + "  ripple: {mesh_order: 50, harmonics: [{order: 1, amplitude: 0.7},"
                            " {order: 2, amplitude: 0.4}]}\n")
          .find(":11: friction.ripple.harmonics: the amplitudes sum to 1.1, must be < 1"),
      std::string::npos);
  EXPECT_NE(JointFileError(head + "  ripple: {mesh_order: 0, harmonics: [{amplitude: 0.1}]}\n")
                .find("friction.ripple.mesh_order = 0 must be in [1, 100000]"),
            std::string::npos);
  EXPECT_NE(JointFileError(head + "  ripple: {mesh_order: 5, harmonics: [{amplitude: -0.1}]}\n")
                .find("friction.ripple.harmonics[0].amplitude = -0.1 must be >= 0"),
            std::string::npos);
  EXPECT_NE(
      JointFileError(head + "  ripple: {mesh_order: 5, harmonics: [{amplitude: 0.1, tooth: 3}]}\n")
          .find("friction.ripple.harmonics[0].tooth"),
      std::string::npos);
}

}  // namespace
}  // namespace stiction::core
