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

#include "stiction/config/config_files.h"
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

// The ConfigError message of `load`ing a file holding `text` ("" if it loads).
template <typename Load>
std::string FileError(const std::string& text, Load load) {
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() /
      ("stiction_unmodelled_" + std::to_string(::getpid()) + ".yaml");
  std::ofstream(path) << text;
  std::string message;
  try {
    load(path.string());
  } catch (const ConfigError& e) {
    message = e.what();
  }
  std::filesystem::remove(path);
  return message;
}

// The same for a joint file.
std::string JointFileError(const std::string& text) {
  return FileError(text, [](const std::string& path) { config::LoadJointFile(path); });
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
  const JointParams joint = config::LoadJointFile(kConfig + "/joints/asymmetric.yaml");
  ASSERT_TRUE(joint.unmodelled_friction.negative_direction);
  const double positive = BreakAwayTorque(joint, 0.5);
  const double negative = BreakAwayTorque(joint, -0.5);
  // Each direction breaks away as a symmetric LuGre joint with that
  // direction's levels does (a slow ramp breaks LuGre away somewhat below Fs:
  // the bristles creep).
  const JointParams nominal = config::LoadJointFile(kConfig + "/joints/nominal.yaml");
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
  const JointParams joint = config::LoadJointFile(kConfig + "/joints/asymmetric.yaml");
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
    const PlantState& s = plant.state();
    // Feedforward of the friction last seen plus velocity feedback: |v − v_ref| stays small.
    plant.Step(s.friction_nm + 20.0 * (velocity_rad_s - s.velocity_rad_s), kServoPeriodS);
    if (k * kServoPeriodS >= 1.0) samples.push_back({s.position_rad, s.friction_nm});
  }
  return samples;
}

TEST(FrictionRipple, FrictionRepeatsWithTheMeshPeriodInPosition) {
  const JointParams joint = config::LoadJointFile(kConfig + "/joints/ripple.yaml");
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
  JointParams joint = config::LoadJointFile(kConfig + "/joints/ripple.yaml");
  const FrictionRipple ripple = *joint.unmodelled_friction.ripple;
  // The plant starts at θ = 0, where ρ = 1 + 0.15 + 0.05 cos 0.7: it breaks
  // away at ρ(0) times the nominal joint's level under the same ramp (and
  // creeps only a hundredth of a mesh period before it does).
  const double rho0 = ripple.Scale(0.0);
  const JointParams nominal = config::LoadJointFile(kConfig + "/joints/nominal.yaml");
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

// Friction [N·m] along a displacement path x(t) [rad] imposed at slow speed
// (presliding): returns F at each listed turning point, in order, driving
// the model straight from one to the next at `speed_rad_s`.
std::vector<double> FrictionAtTurningPoints(FrictionModel& model,
                                            const std::vector<double>& points_rad,
                                            double speed_rad_s = 1e-4, double h_s = 1e-4) {
  model.Reset();
  std::vector<double> forces;
  double x = 0.0;
  double force = 0.0;
  for (const double target : points_rad) {
    const double step = speed_rad_s * h_s;
    const long n = std::lround(std::abs(target - x) / step);
    const double v = target > x ? speed_rad_s : -speed_rad_s;
    for (long k = 0; k < n; ++k) force = model.StepAtVelocity(v, h_s);
    x = target;
    forces.push_back(force);
  }
  return forces;
}

TEST(GeneralizedMaxwellSlip, InnerLoopClosesAtItsTurningPointWhereLuGreDrifts) {
  const JointParams joint = config::LoadJointFile(kConfig + "/joints/gms.yaml");
  ASSERT_TRUE(joint.unmodelled_friction.gms);
  std::unique_ptr<FrictionModel> gms =
      MakeJointFrictionModel(joint.friction, joint.unmodelled_friction);
  const JointParams nominal = config::LoadJointFile(kConfig + "/joints/nominal.yaml");
  std::unique_ptr<FrictionModel> lugre = MakeFrictionModel(nominal.friction);
  // 0 → A = 0.8 mrad → B = 0.3 mrad → A → C = 1.6 mrad; and 0 → C directly.
  const std::vector<double> loop = {0.8e-3, 0.3e-3, 0.8e-3, 1.6e-3};
  const std::vector<double> g = FrictionAtTurningPoints(*gms, loop);
  const std::vector<double> l = FrictionAtTurningPoints(*lugre, loop);
  // Return-point memory: back at A, GMS is where it left A (up to one
  // element's damping d_i·v: the element that slipped on to A the first
  // time arrives at its limit exactly at A the second).
  EXPECT_NEAR(g[2], g[0], 2.0 * 1e-4);
  // Wiping out: past A it continues as if the inner loop never happened.
  EXPECT_NEAR(g[3], FrictionAtTurningPoints(*gms, {1.6e-3})[0], 1e-9);
  // Hysteresis: the unloading branch is below the loading one (B < A).
  EXPECT_LT(g[1], g[0] - 0.2);
  // LuGre's single bristle state does not close the loop: it comes back to A
  // lower by a tenth of Fs or more.
  EXPECT_GT(l[0] - l[2], 0.1) << "lugre at A " << l[0] << " then " << l[2];
}

TEST(GeneralizedMaxwellSlip, VirginCurveIsTheSumOfSaturatingElements) {
  const JointParams joint = config::LoadJointFile(kConfig + "/joints/gms.yaml");
  std::unique_ptr<FrictionModel> gms =
      MakeJointFrictionModel(joint.friction, joint.unmodelled_friction);
  const double speed = 1e-4;  // s(v) = Fs to 1e-4
  const double level = 0.85 + (1.2 - 0.85) * std::exp(-1e-4);
  for (const double x : {0.1e-3, 0.5e-3, 1.0e-3, 2.0e-3, 3.0e-3}) {
    double expected = 0.3 * speed + 2.0 * speed * 0.0;  // σ2 v; damping below
    double sticking_stiffness = 0.0;
    for (const MaxwellSlipElement& e : joint.unmodelled_friction.gms->elements) {
      const double limit = e.weight * level / e.stiffness_nm_rad;
      expected += e.stiffness_nm_rad * std::min(x, limit);
      if (x < limit) sticking_stiffness += e.stiffness_nm_rad;
    }
    expected += 2.0 * sticking_stiffness / 2000.0 * speed;  // d_i·v of sticking elements
    EXPECT_NEAR(FrictionAtTurningPoints(*gms, {x}, speed)[0], expected, 2e-3) << "x = " << x;
  }
}

TEST(GeneralizedMaxwellSlip, JointBreaksAwayByFsAndSlidesOnTheStribeckCurve) {
  const JointParams joint = config::LoadJointFile(kConfig + "/joints/gms.yaml");
  // Gross sliding (2 vs) starts once the elements, α_i·s(v) each, no longer
  // hold the torque: at most Fs = Σ α_i·Fs, and a little before it, because
  // the softest element lets presliding run at rate/k_4 = 2.5 mrad/s, where
  // the slipping elements' Stribeck drop already pulls the joint on.
  for (const double rate : {0.5, -0.5}) {
    const double break_away = std::abs(BreakAwayTorque(joint, rate, 0.02));
    EXPECT_LE(break_away, 1.2 + 1e-3) << "rate " << rate;
    EXPECT_GE(break_away, 0.8 * 1.2) << "rate " << rate;
  }
  EXPECT_NEAR(BreakAwayTorque(joint, 0.5, 0.02), -BreakAwayTorque(joint, -0.5, 0.02), 1e-3);
  EXPECT_NEAR(SlidingFriction(joint, 0.2), 0.85 + 0.3 * 0.2, 1e-6);
  EXPECT_NEAR(SlidingFriction(joint, -0.01), -(0.85 + 0.35 * std::exp(-1.0) + 0.3 * 0.01), 1e-6);
}

TEST(GeneralizedMaxwellSlip, SubstepSatisfiesTheMomentumBalanceAtAnyStep) {
  const JointParams joint = config::LoadJointFile(kConfig + "/joints/gms.yaml");
  for (const double h : {1e-5, 1e-4, 1e-3, 1e-2}) {
    std::unique_ptr<FrictionModel> gms =
        MakeJointFrictionModel(joint.friction, joint.unmodelled_friction);
    const double a = 0.02 / h;
    double v = 0.0;
    for (int k = 0; k < 2000; ++k) {
      const double torque = 1.5 * std::sin(k * 0.01);
      const double b = a * v + torque;
      const double v_next = gms->SolveSubstep(a, b, v, h);
      ASSERT_TRUE(std::isfinite(v_next));
      EXPECT_NEAR(a * v_next, b - gms->friction_nm(), 1e-9 * (1.0 + std::abs(b))) << "h " << h;
      v = v_next;
    }
  }
}

TEST(GeneralizedMaxwellSlip, BadValuesNameTheFileAndField) {
  const std::string head =
      "inertia_kg_m2: 0.02\n"
      "torque_limit_nm: 10.0\n"
      "friction:\n"
      "  model: gms\n"
      "  sigma2_nm_s_rad: 0.3\n"
      "  coulomb_nm: 0.85\n"
      "  static_nm: 1.2\n"
      "  stribeck_velocity_rad_s: 0.01\n"
      "  element_damping_nm_s_rad: 2.0\n"
      "  slip_attraction_nm_s: 20.0\n";
  EXPECT_NE(JointFileError(head + "  elements: [{stiffness_nm_rad: 1000.0, weight: 0.5},"
                                  " {stiffness_nm_rad: 500.0, weight: 0.4}]\n")
                .find("friction.elements: the weights sum to 0.9, must sum to 1"),
            std::string::npos);
  EXPECT_NE(JointFileError(head + "  elements: [{stiffness_nm_rad: -1.0, weight: 1.0}]\n")
                .find(":11: friction.elements[0].stiffness_nm_rad = -1 must be > 0"),
            std::string::npos);
  EXPECT_NE(JointFileError(head).find("friction.elements"), std::string::npos);
  EXPECT_EQ(JointFileError(head + "  elements: [{stiffness_nm_rad: 1000.0, weight: 1.0}]\n"), "");
  // A fitted friction file (or a model compensator's friction) never takes gms.
  EXPECT_NE(
      FileError("friction:\n  model: gms\n  sigma2_nm_s_rad: 0.3\n  coulomb_nm: 0.85\n",
                [](const std::string& path) { config::LoadFrictionFile(path); })
          .find(":2: friction.model = 'gms' must be one of: lugre, stribeck, coulomb-viscous"),
      std::string::npos);
}

TEST(FrictionTemperature, WarmsUpWithTheThermalTimeConstant) {
  JointParams joint = config::LoadJointFile(kConfig + "/joints/thermal.yaml");
  ASSERT_TRUE(joint.unmodelled_friction.thermal);
  FrictionThermalParams& thermal = *joint.unmodelled_friction.thermal;
  // Without the temperature's effect on friction the power is constant and
  // ΔT is exactly first order: (1 − e⁻¹)·R·P at t = τ, R·P at 10 τ.
  thermal.coulomb_per_k = 0.0;
  thermal.viscous_per_k = 0.0;
  std::unique_ptr<FrictionModel> model =
      MakeJointFrictionModel(joint.friction, joint.unmodelled_friction);
  const double velocity = 1.0;
  const double power = (0.85 + 0.3 * velocity) * velocity;  // [W]
  const double h = 1e-3;
  const int per_tau = static_cast<int>(thermal.time_constant_s / h);
  for (int k = 0; k < per_tau; ++k) model->StepAtVelocity(velocity, h);
  EXPECT_NEAR(model->temperature_rise_k(), (1.0 - std::exp(-1.0)) * 15.0 * power, 0.01);
  for (int k = 0; k < 9 * per_tau; ++k) model->StepAtVelocity(velocity, h);
  EXPECT_NEAR(model->temperature_rise_k(), 15.0 * power, 0.01);
  model->Reset();
  EXPECT_EQ(model->temperature_rise_k(), 0.0);
}

TEST(FrictionTemperature, WarmJointSettlesBelowTheColdPowersRiseWithLowerFriction) {
  const JointParams joint = config::LoadJointFile(kConfig + "/joints/thermal.yaml");
  std::unique_ptr<FrictionModel> model =
      MakeJointFrictionModel(joint.friction, joint.unmodelled_friction);
  const double velocity = 1.0;
  const double cold = model->StepAtVelocity(velocity, 1e-3);
  // The steady rise solves ΔT = R·P(ΔT), P = (Fc e^{−α_c ΔT} + σ2 v e^{−α_v ΔT})·v.
  const auto power = [&](double rise) {
    return (0.85 * std::exp(-0.004 * rise) + 0.3 * velocity * std::exp(-0.03 * rise)) * velocity;
  };
  double steady = 0.0;
  for (int i = 0; i < 200; ++i) steady = 15.0 * power(steady);
  double warm = 0.0;
  for (int k = 0; k < 2400000; ++k) warm = model->StepAtVelocity(velocity, 1e-3);  // 10 τ
  EXPECT_NEAR(model->temperature_rise_k(), steady, 0.05);
  EXPECT_LT(steady, 15.0 * cold * velocity - 1.0);  // bounded below the cold power's rise
  EXPECT_NEAR(warm, power(steady) / velocity, 1e-3);
  EXPECT_LT(warm, cold - 0.1);
  // Standing still, it cools back to ambient.
  for (int k = 0; k < 2400000; ++k) model->StepAtVelocity(0.0, 1e-3);
  EXPECT_LT(model->temperature_rise_k(), 1e-3 * steady);
}

TEST(FrictionTemperature, PlantWarmsOverMinutesAtSpeed) {
  const JointParams joint = config::LoadJointFile(kConfig + "/joints/thermal.yaml");
  const std::vector<RippleSample> run = FrictionAtConstantVelocity(joint, 0.5, 300.0);
  // Sampled from 1 s on, every servo period: friction at 0.5 rad/s falls at
  // every half minute (it would not without the thermal state), by about
  // (1 − e^{−270/240})·R·P·(α_c Fc + α_v σ2 v) ≈ 0.03 N·m from 30 s to 300 s.
  double previous = run[29000].friction_nm;
  for (std::size_t k = 59000; k < run.size(); k += 30000) {
    EXPECT_LT(run[k].friction_nm, previous)
        << "at " << 1.0 + static_cast<double>(k) * kServoPeriodS << " s";
    previous = run[k].friction_nm;
  }
  EXPECT_LT(run.back().friction_nm, run[29000].friction_nm - 0.02);
  EXPECT_GT(run.back().friction_nm, run[29000].friction_nm - 0.06);
}

TEST(FrictionTemperature, BadValuesNameTheFileAndField) {
  const std::string head = kJointHead;
  EXPECT_NE(JointFileError(head + "  thermal: {thermal_resistance_k_w: 15.0, time_constant_s: 0.0,"
                                  " coulomb_per_k: 0.004, viscous_per_k: 0.03}\n")
                .find(":11: friction.thermal.time_constant_s = 0 must be > 0"),
            std::string::npos);
  EXPECT_NE(JointFileError(head + "  thermal: {thermal_resistance_k_w: 15.0, time_constant_s: 240,"
                                  " coulomb_per_k: -0.004, viscous_per_k: 0.03}\n")
                .find("friction.thermal.coulomb_per_k = -0.004 must be >= 0"),
            std::string::npos);
  EXPECT_NE(JointFileError(head + "  thermal: {thermal_resistance_k_w: 15.0, time_constant_s: 240,"
                                  " coulomb_per_k: 0.004}\n")
                .find("friction.thermal.viscous_per_k"),
            std::string::npos);
}

}  // namespace
}  // namespace stiction::core
