#include "stiction/core/compensator.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <vector>

#include "stiction/core/errors.h"
#include "stiction/core/model_compensator.h"
#include "stiction/core/trajectory.h"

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

// The reference over the periods after cycle k (what the lane controller
// hands the compensator).
ReferenceHorizon HorizonAfter(const Trajectory& trajectory, std::uint64_t k, double ts) {
  ReferenceHorizon horizon;
  horizon.period_s = ts;
  for (std::size_t h = 0; h < horizon.setpoints.size(); ++h) {
    horizon.setpoints[h] = trajectory.At(static_cast<double>(k + 1 + h) * ts);
  }
  return horizon;
}

ModelCompensatorParams NominalModel(FrictionObserverType observer) {
  ModelCompensatorParams p;  // kv 40, Λ 5, M̂ 0.02, the nominal joint's LuGre friction
  p.observer = observer;
  return p;
}

// On a joint that follows the reference exactly (θm = θd, so e = ė = 0), the
// plan of cycle k is the commands of cycles k+1 … k+H — across the velocity
// reversal at t = 1.5 s too, where the friction feedforward changes sign.
TEST(ModelCompensator, PlannedTorqueIsWhatItCommandsLaterOnTheReference) {
  constexpr double kTs = 0.001;
  TrajectoryParams sine;  // the paper's 0.05 sin(2πt/6)
  const Trajectory trajectory(sine);
  for (const FrictionObserverType observer :
       {FrictionObserverType::kLuGre, FrictionObserverType::kStatic}) {
    SCOPED_TRACE(FrictionObserverName(observer));
    ModelCompensator model(NominalModel(observer));
    std::vector<ControlOutput> out;
    for (std::uint64_t k = 0; k < 1600; ++k) {
      const ReferenceHorizon horizon = HorizonAfter(trajectory, k, kTs);
      ControlInput in;
      in.desired = trajectory.At(static_cast<double>(k) * kTs);
      in.measured_position_rad = in.desired.position_rad;
      in.planned_reference = &horizon;
      out.push_back(model.Update(in, kTs));
      ASSERT_EQ(out.back().planned_periods, kCommandHorizon);
    }
    double largest_change_nm = 0.0;  // how much the torque moves within a horizon
    for (std::size_t k = 1400; k + kCommandHorizon < out.size(); ++k) {
      for (std::size_t h = 0; h < static_cast<std::size_t>(kCommandHorizon); ++h) {
        EXPECT_NEAR(out[k].planned_torque_nm[h], out[k + 1 + h].torque_nm, 1e-12)
            << "k " << k << ", h " << h;
      }
      largest_change_nm = std::max(largest_change_nm,
                                   std::abs(out[k + kCommandHorizon].torque_nm - out[k].torque_nm));
    }
    // The window holds the reversal: within one horizon the command moves by
    // 0.31 N·m with the lugre observer (F̂ turns over along the presliding
    // travel) and by about 2·Fs with the static one (measured); a hold would
    // miss that much.
    std::printf("[ measured ] %s observer: the command moves by up to %.3f N·m within %d periods\n",
                FrictionObserverName(observer), largest_change_nm, kCommandHorizon);
    EXPECT_GT(largest_change_nm, 0.2);
  }
}

// The feedback term is held over the plan (no measurement comes in while the
// joint plays it): with a tracking error, plan minus the exact run's commands
// is kv·r of the cycle that planned.
TEST(ModelCompensator, PlannedTorqueHoldsTheFeedbackTerm) {
  constexpr double kTs = 0.001;
  const Trajectory trajectory(TrajectoryParams{});
  ModelCompensator model(NominalModel(FrictionObserverType::kLuGre));
  ModelCompensator exact(NominalModel(FrictionObserverType::kLuGre));
  ControlOutput planned;
  std::vector<double> exact_torque;
  for (std::uint64_t k = 0; k <= 1000 + kCommandHorizon; ++k) {
    const ReferenceHorizon horizon = HorizonAfter(trajectory, k, kTs);
    ControlInput in;
    in.desired = trajectory.At(static_cast<double>(k) * kTs);
    in.measured_position_rad =
        in.desired.position_rad - 1e-4 * std::sin(0.01 * static_cast<double>(k));
    in.planned_reference = &horizon;
    const ControlOutput o = model.Update(in, kTs);
    if (k == 1000) planned = o;
    in.measured_position_rad = in.desired.position_rad;
    exact_torque.push_back(exact.Update(in, kTs).torque_nm);
  }
  const double feedback_nm = 40.0 * planned.filtered_error_rad_s;
  ASSERT_GT(std::abs(feedback_nm), 1e-3);
  for (std::size_t h = 0; h < static_cast<std::size_t>(kCommandHorizon); ++h) {
    EXPECT_NEAR(planned.planned_torque_nm[h] - exact_torque[1001 + h], feedback_nm, 1e-9) << h;
  }
}

// Without a known reference, and for the compensators that do not plan, the
// plan is empty: the joint holds τ.
TEST(Compensator, NoPlanMeansTheJointHolds) {
  ModelCompensator model(NominalModel(FrictionObserverType::kLuGre));
  ControlInput in;
  EXPECT_EQ(model.Update(in, 0.001).planned_periods, 0);
  PdCompensator pd(FeedbackParams{});
  ReferenceHorizon horizon;
  horizon.period_s = 0.001;
  in.planned_reference = &horizon;
  EXPECT_EQ(pd.Update(in, 0.001).planned_periods, 0);
}

}  // namespace
}  // namespace stiction::core
