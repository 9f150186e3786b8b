// Unit tests of the pure parts of the joint's ROS 2 mirror: the decimation
// and the builtin_interfaces/msg/Time conversion.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "stiction/core/errors.h"
#include "stiction/joint/ros_joint_states.h"

namespace stiction::joint {
namespace {

TEST(RosMirrorDecimation, IsServoRateOverMirrorRateRounded) {
  EXPECT_EQ(RosMirrorDecimation(0.001, 100.0), 10u);
  EXPECT_EQ(RosMirrorDecimation(0.001, 1000.0), 1u);
  EXPECT_EQ(RosMirrorDecimation(0.001, 30.0), 33u);  // 33.3 → 33
  EXPECT_EQ(RosMirrorDecimation(0.001, 400.0), 3u);  // 2.5 → 3 (round half away from zero)
  EXPECT_EQ(RosMirrorDecimation(0.0005, 100.0), 20u);
}

TEST(RosMirrorDecimation, ZeroRateTurnsTheMirrorOff) {
  EXPECT_EQ(RosMirrorDecimation(0.001, 0.0), 0u);
}

TEST(RosMirrorDecimation, RejectsNegativeNonFiniteAndFasterThanServoRates) {
  const auto message = [](double rate) {
    try {
      RosMirrorDecimation(0.001, rate);
    } catch (const core::ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message(-1.0).find("ros.rate_hz = -1"), std::string::npos) << message(-1.0);
  EXPECT_NE(message(std::nan("")).find("must be a finite rate >= 0"), std::string::npos);
  EXPECT_NE(message(2000.0).find("must be <= the servo rate 1000"), std::string::npos)
      << message(2000.0);
}

TEST(RosTime, SplitsNanosecondsIntoSecAndNanosec) {
  const RosTime t = ToRosTime(12'345'678'901LL);
  EXPECT_EQ(t.sec, 12);
  EXPECT_EQ(t.nanosec, 345'678'901u);
  const RosTime zero = ToRosTime(0);
  EXPECT_EQ(zero.sec, 0);
  EXPECT_EQ(zero.nanosec, 0u);
}

TEST(RosTime, NanosecStaysInRangeForNegativeTimes) {
  const RosTime t = ToRosTime(-1);  // 1 ns before the epoch
  EXPECT_EQ(t.sec, -1);
  EXPECT_EQ(t.nanosec, 999'999'999u);
}

TEST(RosTime, SimulatedTimeRoundsToTheNearestNanosecond) {
  // 0.001 · 4711 is not exact in binary; the stamp must still be 4.711 s.
  EXPECT_EQ(SimTimeNs(4711 * 0.001), 4'711'000'000LL);
  EXPECT_EQ(SimTimeNs(0.0), 0);
}

}  // namespace
}  // namespace stiction::joint
