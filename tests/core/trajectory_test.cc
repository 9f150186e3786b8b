#include "stiction/core/trajectory.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "stiction/core/errors.h"

namespace stiction::core {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Central differences of θd and θ̇d must match the analytic θ̇d and θ̈d.
void ExpectConsistentDerivatives(const Trajectory& trajectory, double t0, double t1) {
  const double h = 1e-6;
  for (double t = t0; t <= t1; t += (t1 - t0) / 97.0) {
    const Setpoint s = trajectory.At(t);
    const Setpoint before = trajectory.At(t - h);
    const Setpoint after = trajectory.At(t + h);
    const double scale_v = 1e-6 + std::abs(s.velocity_rad_s);
    const double scale_a = 1e-4 + std::abs(s.acceleration_rad_s2);
    EXPECT_NEAR((after.position_rad - before.position_rad) / (2 * h), s.velocity_rad_s,
                1e-5 * scale_v + 1e-7)
        << "t = " << t;
    EXPECT_NEAR((after.velocity_rad_s - before.velocity_rad_s) / (2 * h), s.acceleration_rad_s2,
                1e-4 * scale_a + 1e-5)
        << "t = " << t;
  }
}

TEST(Trajectory, PaperSineHasAnalyticDerivatives) {
  TrajectoryParams p;
  p.type = TrajectoryType::kSine;
  p.amplitude_rad = 0.05;
  p.period_s = 6.0;
  const Trajectory trajectory(p);
  const Setpoint quarter = trajectory.At(1.5);
  EXPECT_NEAR(quarter.position_rad, 0.05, 1e-15);
  EXPECT_NEAR(quarter.velocity_rad_s, 0.0, 1e-15);
  EXPECT_NEAR(quarter.acceleration_rad_s2, -0.05 * std::pow(2 * kPi / 6.0, 2), 1e-15);
  EXPECT_NEAR(trajectory.At(0.0).velocity_rad_s, 0.05 * 2 * kPi / 6.0, 1e-15);
  ExpectConsistentDerivatives(trajectory, 0.1, 11.9);
  EXPECT_DOUBLE_EQ(p.SettlingTime(), 6.0);
}

TEST(Trajectory, SmoothStepRisesWithContinuousAcceleration) {
  TrajectoryParams p;
  p.type = TrajectoryType::kSmoothStep;
  p.height_rad = 0.02;
  p.start_s = 1.0;
  p.rise_time_s = 0.5;
  const Trajectory trajectory(p);
  EXPECT_DOUBLE_EQ(trajectory.At(0.5).position_rad, 0.0);
  EXPECT_NEAR(trajectory.At(1.25).position_rad, 0.01, 1e-15);  // half way at mid rise
  EXPECT_DOUBLE_EQ(trajectory.At(2.0).position_rad, 0.02);
  EXPECT_DOUBLE_EQ(trajectory.At(2.0).velocity_rad_s, 0.0);
  // θ̈d → 0 at both ends of the rise: no acceleration jump.
  EXPECT_NEAR(trajectory.At(1.0 + 1e-9).acceleration_rad_s2, 0.0, 1e-6);
  EXPECT_NEAR(trajectory.At(1.5 - 1e-9).acceleration_rad_s2, 0.0, 1e-6);
  ExpectConsistentDerivatives(trajectory, 1.01, 1.49);
}

TEST(Trajectory, RampReachesConstantVelocity) {
  TrajectoryParams p;
  p.type = TrajectoryType::kRamp;
  p.velocity_rad_s = -0.01;
  p.start_s = 0.5;
  p.accel_time_s = 0.2;
  const Trajectory trajectory(p);
  EXPECT_DOUBLE_EQ(trajectory.At(0.2).position_rad, 0.0);
  EXPECT_DOUBLE_EQ(trajectory.At(0.6).acceleration_rad_s2, -0.05);
  EXPECT_DOUBLE_EQ(trajectory.At(3.0).velocity_rad_s, -0.01);
  EXPECT_NEAR(trajectory.At(3.0).position_rad, -0.01 * 0.1 - 0.01 * 2.3, 1e-15);
  ExpectConsistentDerivatives(trajectory, 0.71, 3.0);
}

TEST(Trajectory, MultiSineSumsComponents) {
  TrajectoryParams p;
  p.type = TrajectoryType::kMultiSine;
  p.components = {{0.02, 2.0, 0.0}, {0.01, 0.5, 1.0}};
  const Trajectory trajectory(p);
  const double t = 0.3;
  EXPECT_NEAR(trajectory.At(t).position_rad,
              0.02 * std::sin(2 * kPi * t / 2.0) + 0.01 * std::sin(2 * kPi * t / 0.5 + 1.0), 1e-15);
  ExpectConsistentDerivatives(trajectory, 0.0, 4.0);
  EXPECT_DOUBLE_EQ(p.SettlingTime(), 2.0);
}

// The identification sweep: accelerate, hold v with θ̈d exactly 0, decelerate,
// rest; speeds log-spaced, each forward then backward.
TEST(Trajectory, VelocitySweepHoldsEachSpeedWithZeroAcceleration) {
  TrajectoryParams p;
  p.type = TrajectoryType::kVelocitySweep;
  p.sweep.min_speed_rad_s = 1e-3;
  p.sweep.max_speed_rad_s = 1e-1;
  p.sweep.speeds_per_decade = 1;
  p.sweep.dwell_s = 0.25;
  const std::vector<double> speeds = p.sweep.Speeds();
  ASSERT_EQ(speeds, (std::vector<double>{1e-3, -1e-3, 1e-2, -1e-2, 1e-1, -1e-1}));
  const Trajectory trajectory(p);
  double start_s = 0.0;
  for (double v : speeds) {
    const double ta = std::abs(v) / p.sweep.max_acceleration_rad_s2;
    const double plateau = p.sweep.PlateauTime(v);
    EXPECT_GE(plateau, p.sweep.min_plateau_s);
    EXPECT_GE(std::abs(v) * plateau,
              std::min(p.sweep.settle_distance_rad, std::abs(v) * p.sweep.max_plateau_s) - 1e-12);
    const double mid_accel = start_s + 0.5 * ta;
    EXPECT_NEAR(trajectory.At(mid_accel).acceleration_rad_s2,
                std::copysign(p.sweep.max_acceleration_rad_s2, v), 1e-12);
    ExpectConsistentDerivatives(trajectory, start_s + 0.1 * ta, start_s + 0.9 * ta);
    for (double f : {0.01, 0.5, 0.99}) {
      const Setpoint s = trajectory.At(start_s + ta + f * plateau);
      EXPECT_EQ(s.acceleration_rad_s2, 0.0);
      EXPECT_DOUBLE_EQ(s.velocity_rad_s, v);
    }
    ExpectConsistentDerivatives(trajectory, start_s + ta + 0.01 * plateau,
                                start_s + ta + 0.99 * plateau);
    const Setpoint resting = trajectory.At(start_s + 2 * ta + plateau + 0.5 * p.sweep.dwell_s);
    EXPECT_EQ(resting.velocity_rad_s, 0.0);
    EXPECT_EQ(resting.acceleration_rad_s2, 0.0);
    start_s += 2 * ta + plateau + p.sweep.dwell_s;
  }
  EXPECT_NEAR(p.sweep.Duration(), start_s, 1e-9);
  EXPECT_NEAR(p.EndTime(), start_s, 1e-9);
  // Position is continuous across every phase boundary.
  for (double t = 1e-3; t < start_s; t += 1e-3) {
    EXPECT_NEAR(trajectory.At(t).position_rad, trajectory.At(t - 1e-3).position_rad,
                0.1 * 1e-3 + 1e-9)
        << "t = " << t;
  }
}

TEST(TrajectoryParams, OnlyTheSweepHasAnEnd) {
  TrajectoryParams sine;
  EXPECT_TRUE(std::isinf(sine.EndTime()));
}

TEST(TrajectoryParams, ValidateRejectsSweepWithMaxBelowMin) {
  TrajectoryParams p;
  p.type = TrajectoryType::kVelocitySweep;
  p.sweep.max_speed_rad_s = 1e-5;
  try {
    p.Validate();
    FAIL() << "no ValidationError";
  } catch (const ValidationError& e) {
    EXPECT_STREQ(
        e.what(),
        "trajectory.max_speed_rad_s = 1e-05 must be >= trajectory.min_speed_rad_s = 0.0001");
  }
}

TEST(TrajectoryParams, ValidateRejectsNonPositivePeriod) {
  TrajectoryParams p;
  p.period_s = 0.0;
  try {
    Trajectory t(p);
    FAIL();
  } catch (const ValidationError& e) {
    EXPECT_STREQ(e.what(), "trajectory.period_s = 0 must be > 0");
  }
}

}  // namespace
}  // namespace stiction::core
