#include "stiction/core/compensator.h"

#include <gtest/gtest.h>

#include <cmath>

#include "stiction/core/errors.h"

namespace stiction::core {
namespace {

// The presliding profile: rest, triangle 0 → +A → −A → 0, rest, steps ±S.
TEST(TorqueProfile, PlaysTriangleThenStepsAndEndsAtZero) {
  TorqueProfileParams p;  // A 0.6, rate 0.5, S 0.3, hold 0.3, rest 0.2
  EXPECT_DOUBLE_EQ(p.Duration(), 3 * 0.2 + 4 * 1.2 + 4 * 0.3);
  EXPECT_DOUBLE_EQ(p.TorqueAt(0.1), 0.0);
  EXPECT_NEAR(p.TorqueAt(0.2 + 1.2), 0.6, 1e-12);   // peak +A
  EXPECT_NEAR(p.TorqueAt(0.2 + 3.6), -0.6, 1e-12);  // peak −A
  EXPECT_NEAR(p.TorqueAt(0.2 + 4.8 - 0.1), -0.05, 1e-12);
  EXPECT_DOUBLE_EQ(p.TorqueAt(5.0 + 0.2 + 0.15), 0.3);  // +S
  EXPECT_DOUBLE_EQ(p.TorqueAt(5.2 + 0.45), 0.0);
  EXPECT_DOUBLE_EQ(p.TorqueAt(5.2 + 0.75), -0.3);  // −S
  EXPECT_DOUBLE_EQ(p.TorqueAt(p.Duration() - 0.01), 0.0);
  EXPECT_DOUBLE_EQ(p.TorqueAt(p.Duration() + 5.0), 0.0);
}

TEST(TorqueProfileCompensator, CountsServoPeriodsAndIgnoresFeedback) {
  TorqueProfileCompensator c(TorqueProfileParams{});
  ControlInput in;
  in.measured_position_rad = 0.3;  // feedback has no effect on the torque
  const double ts = 0.001;
  for (int k = 0; k < 1400; ++k) {
    const ControlOutput out = c.Update(in, ts);
    EXPECT_DOUBLE_EQ(out.torque_nm, TorqueProfileParams{}.TorqueAt(k * ts)) << "k = " << k;
    EXPECT_DOUBLE_EQ(out.tracking_error_rad, -0.3);
  }
  c.Reset();
  EXPECT_DOUBLE_EQ(c.Update(in, ts).torque_nm, 0.0);
}

TEST(TorqueProfileCompensator, RejectsNonFiniteInputAndHoldsTorque) {
  TorqueProfileCompensator c(TorqueProfileParams{});
  ControlInput in;
  for (int k = 0; k < 500; ++k) c.Update(in, 0.001);
  const double held = c.Update(in, 0.001).torque_nm;
  in.measured_position_rad = std::nan("");
  const ControlOutput out = c.Update(in, 0.001);
  EXPECT_TRUE(out.input_rejected);
  EXPECT_DOUBLE_EQ(out.torque_nm, held);
  EXPECT_EQ(c.rejected_inputs(), 1u);
}

TEST(TorqueProfileParams, ValidateNamesTheField) {
  TorqueProfileParams p;
  p.ramp_rate_nm_s = 0.0;
  try {
    p.Validate();
    FAIL() << "no ValidationError";
  } catch (const ValidationError& e) {
    EXPECT_STREQ(e.what(), "torque_profile.ramp_rate_nm_s = 0 must be > 0");
  }
}

}  // namespace
}  // namespace stiction::core
