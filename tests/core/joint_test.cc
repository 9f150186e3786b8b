// The joint plant: accuracy of its implicit sub-stepping against a fine
// reference, and the drive/sensor/load/drift features around the mechanics.
#include "stiction/core/joint.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "stiction/core/friction_equations.h"

namespace stiction::core {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kServoS = 1e-3;  // the nominal servo period [s]

// Records a measured figure in the test's XML output (--gtest_output=xml).
void Record(const std::string& key, double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.6g", value);
  ::testing::Test::RecordProperty(key, buffer);
}

// The nominal joint of config/joints/nominal.yaml (the JointParams defaults):
// M = 0.02, σ0 = 2000, σ1 = 2, σ2 = 0.3, Fc = 0.85, Fs = 1.2, vs = 0.01.
JointParams Nominal() { return JointParams{}; }

// A joint without friction (Coulomb-viscous with Fc = Fs = σ2 = 0).
JointParams Frictionless() {
  JointParams j;
  j.friction.model = FrictionModelType::kCoulombViscous;
  j.friction.coulomb_nm = 0.0;
  j.friction.static_nm = 0.0;
  j.friction.sigma2_nm_s_rad = 0.0;
  return j;
}

// ---------------------------------------------------------------------------
// Integration accuracy

// Open-loop torque for the servo cycle k, held over the cycle: 1.6 sin(πt)
// N·m. |τ| < Fs for |sin| < 0.75, so each half period starts stuck
// (presliding), breaks away near 0.27 s, slides up to 2.4 rad/s and reverses.
double ProfileTorque(int k) { return 1.6 * std::sin(kPi * k * kServoS); }
constexpr int kProfileCycles = 4000;  // 4 s

// Position at the end of each 1 ms cycle, the plant run at `period_s` with
// `substeps`, each cycle's torque held over the 1e-3/period_s plant steps of
// that cycle (the same zero-order-held sequence for every run).
std::vector<double> RunProfile(int substeps, double period_s) {
  JointParams j = Nominal();
  j.integration_substeps = substeps;
  JointPlant plant(j, {}, {}, 1);
  const int per_cycle = static_cast<int>(std::lround(kServoS / period_s));
  std::vector<double> x;
  x.reserve(kProfileCycles);
  for (int k = 0; k < kProfileCycles; ++k) {
    for (int i = 0; i < per_cycle; ++i) plant.Step(ProfileTorque(k), period_s);
    x.push_back(plant.state().position_rad);
  }
  return x;
}

// Plain explicit Euler on M v̇ = τ − F(v, z), ż = BristleRate(v, z), with the
// same templated equations the plant uses; `substeps` per 1 ms cycle.
std::vector<double> RunExplicitEuler(int substeps) {
  const JointParams j = Nominal();
  const FrictionCoefficients<double> c = j.friction.Coefficients();
  const double h = kServoS / substeps;
  double x = 0.0;
  double v = 0.0;
  double z = 0.0;
  std::vector<double> xs;
  for (int k = 0; k < kProfileCycles; ++k) {
    for (int i = 0; i < substeps; ++i) {
      const double z_rate = BristleRate(c, v, z);
      const double friction = LuGreFriction(c, v, z, z_rate);
      x += h * v;
      v += h * (ProfileTorque(k) - friction) / j.inertia_kg_m2;
      z += h * z_rate;
    }
    xs.push_back(x);
  }
  return xs;
}

double MaxDifference(const std::vector<double>& a, const std::vector<double>& b) {
  double max_diff = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double d = std::abs(a[i] - b[i]);
    if (!std::isfinite(d)) return std::numeric_limits<double>::infinity();
    max_diff = std::max(max_diff, d);
  }
  return max_diff;
}

TEST(JointPlant, TenSubstepsAtOneMillisecondMatchOneMicrosecondReference) {
  // Reference: 1 µs plant steps, one sub-step each (h = 1e-6 s; the scheme is
  // first order, so its own error is ~1e-5 rad, 1/100 of the tolerance).
  const std::vector<double> reference = RunProfile(1, 1e-6);
  // The profile must actually exercise stick, slide and reversal.
  const double x_peak = *std::max_element(reference.begin(), reference.end());
  EXPECT_GT(x_peak, 1.0);                                       // slid about 1 rad forward
  EXPECT_LT(std::abs(reference[3999]), 1e-2);                   // and back again
  EXPECT_LT(std::abs(reference[1100] - reference[950]), 1e-3);  // stuck around τ = 0

  // Measured max |Δθ| over the 4 s: 1.325e-3 rad with the default 10
  // sub-steps (the error is made at break-away, where the relaxation rate
  // σ0|v|/g lags one sub-step); 1.39e-2 with 1 sub-step; 1.20e-4 with 100.
  // Tolerance 2e-3 rad: 50 % margin, yet 1 sub-step fails it 7-fold.
  constexpr double kToleranceRad = 2e-3;
  const double diff_10 = MaxDifference(RunProfile(10, kServoS), reference);
  const double diff_1 = MaxDifference(RunProfile(1, kServoS), reference);
  const double diff_100 = MaxDifference(RunProfile(100, kServoS), reference);
  Record("max_diff_10_substeps_rad", diff_10);
  Record("max_diff_1_substep_rad", diff_1);
  Record("max_diff_100_substeps_rad", diff_100);
  EXPECT_LT(diff_10, kToleranceRad);
  EXPECT_GT(diff_1, kToleranceRad);
  EXPECT_LT(diff_100, 0.2 * diff_10);  // converges (first order: ~0.1)

  // Plain explicit Euler at 1 ms is unstable here: the sliding bristle mode
  // has rate σ0|v|/g ≈ 5600 1/s at 2.4 rad/s, h·rate ≈ 5.6 > 2, and the
  // presliding mode (√(σ0/M) = 316 rad/s, ζ ≈ 0.3) is barely damped by
  // explicit Euler. It diverges to non-finite values. (At 0.1 ms it is within
  // the stability limit and measures 8.3e-5 rad; the implicit scheme has no
  // such limit.)
  const double euler_1 = MaxDifference(RunExplicitEuler(1), reference);
  const double euler_10 = MaxDifference(RunExplicitEuler(10), reference);
  Record("max_diff_explicit_euler_1ms_rad", euler_1);
  Record("max_diff_explicit_euler_0.1ms_rad", euler_10);
  EXPECT_GT(euler_1, 1.0);
}

TEST(JointPlant, ViscousStiffnessAndGravityTermsEnterTheBalance) {
  // Without friction, M θ̈ + C θ̇ + K θ + G sin θ = τ.
  // Viscous only (C = 0.04): terminal velocity τ/C = 5 rad/s, reached to
  // e^-20 after 10 s (M/C = 0.5 s).
  JointParams viscous = Frictionless();
  viscous.viscous_nm_s_rad = 0.04;
  JointPlant coasting(viscous, {}, {}, 1);
  for (int k = 0; k < 10000; ++k) coasting.Step(0.2, kServoS);
  EXPECT_NEAR(coasting.state().velocity_rad_s, 5.0, 1e-6);
  // Spring and gravity (C = 0.2 damps them, ζ ≈ 0.6): the rest position
  // solves θ + 0.5 sin θ = 0.8 (K = 1, G = 0.5, τ = 0.8).
  JointParams spring = Frictionless();
  spring.viscous_nm_s_rad = 0.2;
  spring.stiffness_nm_rad = 1.0;
  spring.gravity_nm = 0.5;
  JointPlant settled(spring, {}, {}, 1);
  for (int k = 0; k < 5000; ++k) settled.Step(0.8, kServoS);
  double theta = 0.8;
  for (int i = 0; i < 50; ++i)
    theta -= (theta + 0.5 * std::sin(theta) - 0.8) / (1.0 + 0.5 * std::cos(theta));
  EXPECT_NEAR(theta, 0.5421, 1e-4);
  EXPECT_NEAR(settled.state().position_rad, theta, 1e-9);
  EXPECT_NEAR(settled.state().velocity_rad_s, 0.0, 1e-9);
}

// ---------------------------------------------------------------------------
// Drive

TEST(JointPlant, TorqueLimitClampsAppliedTorque) {
  JointParams j = Nominal();
  j.torque_limit_nm = 2.0;
  JointPlant plant(j, {}, {}, 1);
  struct Case {
    double command;
    double applied;
    bool saturated;
  };
  for (const Case& c : {Case{5.0, 2.0, true}, Case{-5.0, -2.0, true}, Case{1.5, 1.5, false},
                        Case{2.0, 2.0, false}, Case{-2.0, -2.0, false}}) {
    plant.Step(c.command, kServoS);
    EXPECT_EQ(plant.state().commanded_torque_nm, c.command);
    EXPECT_EQ(plant.state().applied_torque_nm, c.applied);
    EXPECT_EQ(plant.state().torque_saturated, c.saturated) << c.command;
  }
  // The mechanics see the clamped torque: 5 N·m commanded moves the joint
  // exactly as 2 N·m does.
  JointPlant over(j, {}, {}, 1);
  JointPlant at_limit(j, {}, {}, 1);
  for (int k = 0; k < 300; ++k) {
    over.Step(5.0, kServoS);
    at_limit.Step(2.0, kServoS);
  }
  EXPECT_EQ(over.state().position_rad, at_limit.state().position_rad);
  EXPECT_GT(over.state().position_rad, 0.1);
}

TEST(JointPlant, NonFiniteCommandIsTreatedAsZero) {
  for (const double bad :
       {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
        -std::numeric_limits<double>::infinity()}) {
    JointPlant plant(Nominal(), {}, {}, 1);
    JointPlant twin(Nominal(), {}, {}, 1);
    for (int k = 0; k < 300; ++k) {  // sliding at ~1 rad/s by now
      plant.Step(1.5, kServoS);
      twin.Step(1.5, kServoS);
    }
    ASSERT_GT(plant.state().velocity_rad_s, 0.5);
    for (int k = 0; k < 200; ++k) {
      plant.Step(bad, kServoS);
      twin.Step(0.0, kServoS);
      ASSERT_TRUE(std::isfinite(plant.state().position_rad));
      EXPECT_EQ(plant.state().commanded_torque_nm, 0.0);
      EXPECT_EQ(plant.state().applied_torque_nm, 0.0);
      EXPECT_FALSE(plant.state().torque_saturated);
    }
    EXPECT_EQ(plant.state().position_rad, twin.state().position_rad);
    EXPECT_EQ(plant.state().velocity_rad_s, twin.state().velocity_rad_s);
    EXPECT_EQ(plant.state().bristle_state_rad, twin.state().bristle_state_rad);
    EXPECT_EQ(plant.state().friction_nm, twin.state().friction_nm);
  }
}

// ---------------------------------------------------------------------------
// Encoder

TEST(JointPlant, EncoderReadsMultiplesOfItsQuantum) {
  JointParams j = Frictionless();
  j.encoder.counts_per_rev = 4096;
  const double quantum = 2.0 * kPi / 4096.0;
  JointPlant plant(j, {}, {}, 1);
  int coarse = 0;  // readings off the truth by more than a quarter quantum
  for (int k = 0; k < 2000; ++k) {
    plant.Step(0.01 * std::sin(2.0 * kPi * k * kServoS), kServoS);  // ±0.16 rad
    const double truth = plant.state().position_rad;
    const double reading = plant.MeasurePosition();
    const double counts = reading / quantum;
    ASSERT_NEAR(counts, std::round(counts), 1e-6) << "k = " << k;
    ASSERT_LE(std::abs(reading - truth), 0.5 * quantum + 1e-12) << "k = " << k;
    if (std::abs(reading - truth) > 0.25 * quantum) ++coarse;
  }
  EXPECT_GT(coarse, 200);  // the quantisation is really there (≈ half of them)

  JointPlant ideal(Frictionless(), {}, {}, 1);
  for (int k = 0; k < 10; ++k) ideal.Step(0.01, kServoS);
  EXPECT_EQ(ideal.MeasurePosition(), ideal.state().position_rad);
}

std::vector<double> NoisyReadings(std::uint64_t seed) {
  JointParams j = Nominal();
  j.encoder.noise_std_rad = 1e-3;
  JointPlant plant(j, {}, {}, seed);
  std::vector<double> readings;
  for (int k = 0; k < 4000; ++k) {
    plant.Step(0.0, kServoS);  // at rest: reading − θ is pure noise, θ = 0
    readings.push_back(plant.MeasurePosition() - plant.state().position_rad);
  }
  return readings;
}

TEST(JointPlant, EncoderNoiseIsDeterministicForASeed) {
  const std::vector<double> a = NoisyReadings(42);
  const std::vector<double> b = NoisyReadings(42);
  const std::vector<double> other = NoisyReadings(43);
  EXPECT_EQ(a, b);
  std::size_t same = 0;
  for (std::size_t i = 0; i < a.size(); ++i) same += a[i] == other[i] ? 1 : 0;
  EXPECT_EQ(same, 0u);
  // Gaussian with σ = 1e-3 rad: 4000 samples estimate σ within ~1.1 % and the
  // mean within 1.6e-5 (one standard error).
  double sum = 0.0;
  double sum_sq = 0.0;
  for (const double e : a) {
    sum += e;
    sum_sq += e * e;
  }
  const double n = static_cast<double>(a.size());
  const double mean = sum / n;
  const double stddev = std::sqrt(sum_sq / n - mean * mean);
  Record("noise_mean_rad", mean);
  Record("noise_std_rad", stddev);
  EXPECT_NEAR(mean, 0.0, 8e-5);
  EXPECT_NEAR(stddev, 1e-3, 0.06e-3);
}

// ---------------------------------------------------------------------------
// Friction drift

TEST(JointPlant, FrictionDriftStepsAndRampsAtItsTimes) {
  DriftEvent step;
  step.start_s = 0.5005;  // between the cycles starting at 0.500 and 0.501 s
  step.coulomb_scale = 1.5;
  step.static_scale = 1.5;
  step.sigma0_scale = 2.0;
  DriftEvent ramp;
  ramp.start_s = 1.0;
  ramp.ramp_s = 1.0;
  ramp.coulomb_scale = 2.0;
  ramp.static_scale = 2.0;
  JointPlant plant(Nominal(), {}, {ramp, step}, 1);  // sorted by start time
  const auto run_until = [&](int cycles) {
    while (plant.state().time_s < cycles * kServoS - 0.5 * kServoS) plant.Step(0.0, kServoS);
  };
  run_until(501);  // the last cycle started at 0.500 s
  EXPECT_EQ(plant.current_friction().coulomb_nm, 0.85);
  EXPECT_EQ(plant.current_friction().static_nm, 1.2);
  run_until(502);  // this cycle started at 0.501 s
  EXPECT_NEAR(plant.current_friction().coulomb_nm, 1.275, 1e-12);
  EXPECT_NEAR(plant.current_friction().static_nm, 1.8, 1e-12);
  EXPECT_NEAR(plant.current_friction().sigma0_nm_rad, 4000.0, 1e-9);
  EXPECT_EQ(plant.current_friction().sigma1_nm_s_rad, 2.0);
  run_until(1501);  // cycle started at 1.5 s: half-way up the ramp, ×1.5
  EXPECT_NEAR(plant.current_friction().coulomb_nm, 0.85 * 1.5, 1e-9);
  EXPECT_NEAR(plant.current_friction().static_nm, 1.2 * 1.5, 1e-9);
  EXPECT_EQ(plant.current_friction().sigma0_nm_rad, 2000.0);  // the later event replaces
  run_until(2600);
  EXPECT_NEAR(plant.current_friction().coulomb_nm, 1.7, 1e-12);
  EXPECT_NEAR(plant.current_friction().static_nm, 2.4, 1e-12);
}

TEST(JointPlant, DriftedFrictionHoldsATorqueThatNominalFrictionDoesNot) {
  // 1.5 N·m exceeds the nominal Fs = 1.2 but not the drifted Fs = 2.4. Applied
  // as a step, it makes the drifted joint slip 4.8e-3 rad in the first 30 ms
  // (an infinitely fast force rise breaks the bristles loose near Fc; see
  // LuGre.BreakAwayForceFallsAsForceRateRises), after which the bristles hold
  // it: σ0·z = 1.5 N·m, v = 0. The nominal joint slides on to > 0.5 rad.
  DriftEvent doubled;
  doubled.coulomb_scale = 2.0;
  doubled.static_scale = 2.0;
  JointPlant nominal(Nominal(), {}, {}, 1);
  JointPlant drifted(Nominal(), {}, {doubled}, 1);
  double drifted_x_at_half = 0.0;
  for (int k = 0; k < 1000; ++k) {
    nominal.Step(1.5, kServoS);
    drifted.Step(1.5, kServoS);
    if (k == 499) drifted_x_at_half = drifted.state().position_rad;
  }
  EXPECT_GT(nominal.state().position_rad, 0.5);
  EXPECT_GT(nominal.state().velocity_rad_s, 1.0);
  EXPECT_LT(std::abs(drifted.state().position_rad), 1e-2);
  EXPECT_NEAR(drifted.state().position_rad, drifted_x_at_half, 1e-9);  // held
  EXPECT_LT(std::abs(drifted.state().velocity_rad_s), 1e-9);
  EXPECT_NEAR(drifted.state().friction_nm, 1.5, 1e-6);
  Record("drifted_slip_rad", drifted.state().position_rad);
}

// ---------------------------------------------------------------------------
// Load

TEST(JointPlant, ConstantLoadTorqueOpposesTheDrive) {
  LoadParams load;
  load.constant_nm = 0.5;
  load.steps.push_back(LoadStep{0.5005, 0.0, 0.0});  // removed from the 0.501 s cycle on
  JointPlant plant(Frictionless(), load, {}, 1);
  for (int k = 0; k < 501; ++k) plant.Step(0.0, kServoS);
  // M v̇ = −0.5 N·m for 0.501 s: v = −0.5/0.02·0.501 = −12.525 rad/s (the
  // implicit step is exact for a constant torque).
  EXPECT_NEAR(plant.state().velocity_rad_s, -12.525, 1e-9);
  EXPECT_EQ(plant.state().load_torque_nm, 0.5);
  for (int k = 0; k < 499; ++k) plant.Step(0.0, kServoS);
  EXPECT_NEAR(plant.state().velocity_rad_s, -12.525, 1e-9);  // coasting, load gone
  EXPECT_EQ(plant.state().load_torque_nm, 0.0);

  // Commanding the load torque holds the joint exactly at rest.
  JointPlant held(Frictionless(), load, {}, 1);
  for (int k = 0; k < 500; ++k) held.Step(0.5, kServoS);
  EXPECT_EQ(held.state().position_rad, 0.0);
  EXPECT_EQ(held.state().velocity_rad_s, 0.0);
}

struct Coast {
  double stop_s{-1.0};               // first time v = 0 after the drive ends
  double load_while_moving_nm{0.0};  // load torque 50 ms into the coast
  double velocity_while_moving{0.0};
  double position_at_stop{0.0};
  double position_at_end{0.0};
};

// Drives Fc = 0.1 N·m, M = 0.02 with `direction`·0.5 N·m for 0.1 s (to
// 2 rad/s), then lets it coast with 0 N·m; a brake `brake_nm` engages from the
// 0.101 s cycle on (a LoadStep).
Coast CoastDown(double brake_nm, double direction) {
  JointParams j = Frictionless();
  j.friction.coulomb_nm = 0.1;
  j.friction.static_nm = 0.1;
  LoadParams load;
  load.steps.push_back(LoadStep{0.1005, 0.0, brake_nm});
  JointPlant plant(j, load, {}, 1);
  Coast coast;
  for (int k = 0; k < 1000; ++k) {
    plant.Step(k < 100 ? direction * 0.5 : 0.0, kServoS);
    const PlantState& s = plant.state();
    if (k == 150) {
      coast.load_while_moving_nm = s.load_torque_nm;
      coast.velocity_while_moving = s.velocity_rad_s;
    }
    if (k >= 100 && coast.stop_s < 0.0 && s.velocity_rad_s == 0.0) {
      coast.stop_s = s.time_s;
      coast.position_at_stop = s.position_rad;
    }
  }
  coast.position_at_end = plant.state().position_rad;
  return coast;
}

TEST(JointPlant, BrakeOpposesMotionAndStopsACoastingJointSooner) {
  // Without the brake the coast decelerates at Fc/M = 5 rad/s²: 2 rad/s stops
  // at 0.1 + 0.4 = 0.5 s. With 0.3 N·m of brake from 0.101 s (v = 1.995
  // rad/s then) it decelerates at (0.1 + 0.3)/M = 20 rad/s²: stops at
  // 0.101 + 1.995/20 = 0.20075 s.
  for (const double direction : {1.0, -1.0}) {
    const Coast free = CoastDown(0.0, direction);
    const Coast braked = CoastDown(0.3, direction);
    EXPECT_NEAR(free.stop_s, 0.5, 2e-3) << direction;
    EXPECT_NEAR(braked.stop_s, 0.20075, 2e-3) << direction;
    // The brake torque has the sign of the velocity (it opposes it) and its
    // full size away from v = 0 (tanh(1.5/1e-3) = 1).
    EXPECT_GT(braked.velocity_while_moving * direction, 0.5);
    EXPECT_NEAR(braked.load_while_moving_nm, direction * 0.3, 1e-12);
    EXPECT_EQ(free.load_while_moving_nm, 0.0);
    // Stopped, the brake neither pushes the joint on nor back.
    EXPECT_EQ(braked.position_at_end, braked.position_at_stop);
    EXPECT_LT(std::abs(braked.position_at_stop), std::abs(free.position_at_stop));
    Record(direction > 0 ? "stop_s_free" : "stop_s_free_negative", free.stop_s);
    Record(direction > 0 ? "stop_s_braked" : "stop_s_braked_negative", braked.stop_s);
  }
}

// ---------------------------------------------------------------------------
// Reset

TEST(JointPlant, ResetGivesAnIdenticalRerun) {
  JointParams j = Nominal();
  j.encoder.counts_per_rev = 1 << 16;
  j.encoder.noise_std_rad = 1e-4;
  LoadParams load;
  load.brake_nm = 0.1;
  load.steps.push_back(LoadStep{0.3, 0.2, 0.3});
  DriftEvent drift;
  drift.start_s = 0.2;
  drift.ramp_s = 0.5;
  drift.coulomb_scale = 1.3;
  drift.static_scale = 1.3;
  JointPlant plant(j, load, {drift}, 7);
  const auto run = [&plant] {
    std::vector<double> trace;
    for (int k = 0; k < 1500; ++k) {
      plant.Step(2.0 * std::sin(2.0 * kPi * k * kServoS), kServoS);
      trace.push_back(plant.MeasurePosition());
      trace.push_back(plant.state().position_rad);
      trace.push_back(plant.state().velocity_rad_s);
      trace.push_back(plant.state().friction_nm);
      trace.push_back(plant.state().load_torque_nm);
    }
    return trace;
  };
  const std::vector<double> first = run();
  EXPECT_NE(plant.current_friction().coulomb_nm, 0.85);  // the drift did act
  plant.Reset();
  EXPECT_EQ(plant.state().time_s, 0.0);
  EXPECT_EQ(plant.state().position_rad, 0.0);
  EXPECT_EQ(plant.state().velocity_rad_s, 0.0);
  EXPECT_EQ(plant.state().bristle_state_rad, 0.0);
  EXPECT_EQ(plant.current_friction().coulomb_nm, 0.85);
  const std::vector<double> second = run();
  EXPECT_EQ(first, second);
  EXPECT_GT(*std::max_element(first.begin(), first.end()), 0.1);  // it really moved
}

}  // namespace
}  // namespace stiction::core
