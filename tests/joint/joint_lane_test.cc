// Unit tests of one lane of a joint process (plant + gate + state message),
// without DDS: what the lockstep and real-time drivers rely on.
#include "stiction/joint/joint_lane.h"

#include <gtest/gtest.h>
#include <stiction/wire/stiction.h>

#include <cmath>
#include <limits>

#include "stiction/core/errors.h"
#include "stiction/joint/ros_effort_command.h"

namespace stiction::joint {
namespace {

constexpr std::uint32_t kLane = 42;
constexpr std::int64_t kMs = 1'000'000;

core::ScenarioParams Scenario() {
  core::ScenarioParams s;
  s.servo_period_s = 0.001;
  s.duration_s = 0.05;  // 50 cycles
  s.seed = 7;
  return s;
}

JointLane MakeLane(const core::JointParams& joint = {}) {
  SafetyParams safety;
  safety.command_timeout_s = 0.005;
  safety.rearm_after_commands = 3;
  return JointLane(Scenario(), joint, "j1", kLane, safety);
}

GateCommand Answer(std::uint64_t k, double torque) { return {kLane, k, torque}; }

TEST(JointLane, LockstepAppliesTheAnswerToTheCurrentStateOverThePeriod) {
  JointLane lane = MakeLane();
  wire::JointState s;
  lane.FillState(s, 123);
  EXPECT_EQ(s.sequence(), 0u);
  EXPECT_EQ(s.lane_id(), kLane);
  EXPECT_EQ(s.source_stamp_ns(), 123);
  ASSERT_TRUE(lane.OfferLockstep(Answer(0, 2.0)));
  lane.Step();
  lane.FillState(s, 0);
  EXPECT_EQ(s.sequence(), 1u);
  EXPECT_DOUBLE_EQ(s.commanded_torque_nm(), 2.0);
  EXPECT_EQ(s.applied_commands(), 1u);
  EXPECT_EQ(lane.counters().cycles, 1u);
}

TEST(JointLane, LockstepRepeatIsADuplicateAndAnOlderAnswerIsLateNotApplied) {
  JointLane lane = MakeLane();
  wire::JointState s;
  lane.FillState(s, 0);
  ASSERT_TRUE(lane.OfferLockstep(Answer(0, 1.0)));
  CommandVerdict v{};
  EXPECT_FALSE(lane.OfferLockstep(Answer(0, 1.0), &v));  // the controller's repeat
  EXPECT_EQ(v, CommandVerdict::kDuplicate);
  lane.Step();
  lane.FillState(s, 0);
  EXPECT_EQ(s.fault_flags() & wire::kFaultCommandRejectedLastCycle, 0u) << "a repeat is no fault";
  EXPECT_FALSE(lane.OfferLockstep(Answer(0, 1.0), &v));
  EXPECT_EQ(v, CommandVerdict::kDuplicate);
  const JointLaneCounters c = lane.counters();
  EXPECT_EQ(c.applied_commands, 1u);
  EXPECT_EQ(c.duplicate_commands, 2u);
  EXPECT_EQ(c.rejected_commands, 0u);
}

TEST(JointLane, ARejectedCommandIsCountedFlaggedOnTheNextStateAndNeverApplied) {
  JointLane lane = MakeLane();
  wire::JointState s;
  lane.FillState(s, 0);
  CommandVerdict v{};
  EXPECT_FALSE(lane.OfferLockstep(Answer(0, std::numeric_limits<double>::quiet_NaN()), &v));
  EXPECT_EQ(v, CommandVerdict::kNotFinite);
  EXPECT_FALSE(lane.OfferLockstep({kLane + 1, 0, 1.0}, &v));
  EXPECT_EQ(v, CommandVerdict::kOtherLane);
  EXPECT_FALSE(lane.OfferLockstep(Answer(5, 1.0), &v));
  EXPECT_EQ(v, CommandVerdict::kFuture);
  ASSERT_TRUE(lane.OfferLockstep(Answer(0, 0.5)));
  lane.Step();
  lane.FillState(s, 0);
  EXPECT_NE(s.fault_flags() & wire::kFaultCommandRejectedLastCycle, 0u);
  EXPECT_EQ(s.rejected_commands(), 3u);
  EXPECT_DOUBLE_EQ(s.commanded_torque_nm(), 0.5);
  lane.FillState(s, 0);  // the flag belonged to the cycle that ended
  EXPECT_EQ(s.fault_flags() & wire::kFaultCommandRejectedLastCycle, 0u);
}

TEST(JointLane, RealtimeStartsDisarmedArmsEntersSafeStateAndReArms) {
  JointLane lane = MakeLane();
  wire::JointState s;
  std::int64_t now = 0;
  lane.StartDisarmed(now);
  const auto cycle = [&](bool answer, double torque) {
    lane.FillState(s, now);
    if (answer) {
      EXPECT_TRUE(lane.OfferRealtime(Answer(lane.sequence(), torque)));
    }
    now += kMs;
    const SafetyTransition t = lane.CloseWindow(now, false);
    lane.Step();
    return t;
  };
  EXPECT_EQ(cycle(true, 1.0), SafetyTransition::kNone);
  EXPECT_EQ(cycle(true, 1.0), SafetyTransition::kNone);
  EXPECT_EQ(cycle(true, 1.0), SafetyTransition::kArmed) << "armed by 3 fresh commands";
  lane.FillState(s, now);
  EXPECT_EQ(s.fault_flags() & wire::kFaultSafeState, 0u);
  EXPECT_DOUBLE_EQ(s.commanded_torque_nm(), 1.0);
  // The controller goes silent: held torque until the 5 ms timeout, then safe.
  SafetyTransition t = SafetyTransition::kNone;
  int silent = 0;
  while (t != SafetyTransition::kEnteredSafeState && silent < 20) {
    now += kMs;
    t = lane.CloseWindow(now, false);
    lane.Step();
    ++silent;
  }
  ASSERT_EQ(t, SafetyTransition::kEnteredSafeState);
  EXPECT_GE(silent, 5);
  EXPECT_LE(silent, 6);
  lane.FillState(s, now);
  EXPECT_NE(s.fault_flags() & wire::kFaultSafeState, 0u);
  EXPECT_NE(s.fault_flags() & wire::kFaultCommandMissing, 0u);
  EXPECT_EQ(lane.gate().TorqueToApply(), 0.0) << "the safe state applies nothing";
  // Three fresh commands re-arm it.
  EXPECT_EQ(cycle(true, 0.3), SafetyTransition::kNone);
  EXPECT_EQ(cycle(true, 0.3), SafetyTransition::kNone);
  EXPECT_EQ(cycle(true, 0.3), SafetyTransition::kArmed);
  EXPECT_EQ(lane.counters().safe_state_entries, 1u);
}

TEST(JointLane, RealtimeAppliesAnOlderAnswerAsLateAndARepeatIsNotFresh) {
  JointLane lane = MakeLane();
  wire::JointState s;
  lane.StartDisarmed(0);
  for (int k = 0; k < 3; ++k) {  // arm
    lane.FillState(s, 0);
    lane.OfferRealtime(Answer(lane.sequence(), 1.0));
    lane.CloseWindow((k + 1) * kMs, false);
    lane.Step();
  }
  lane.FillState(s, 0);  // state 3: only a repeat of the answer to 2
  EXPECT_FALSE(lane.OfferRealtime(Answer(2, 1.0)));
  EXPECT_FALSE(lane.answered_on_time());
  lane.CloseWindow(4 * kMs, false);
  lane.Step();
  lane.FillState(s, 0);  // state 4: the answer to 3 arrives now
  EXPECT_NE(s.fault_flags() & wire::kFaultCommandMissing, 0u);
  EXPECT_FALSE(lane.OfferRealtime(Answer(3, 0.7))) << "not on time for state 4";
  lane.CloseWindow(5 * kMs, false);
  lane.Step();
  lane.FillState(s, 0);
  EXPECT_NE(s.fault_flags() & wire::kFaultCommandLate, 0u);
  EXPECT_DOUBLE_EQ(s.commanded_torque_nm(), 0.7) << "the late answer is applied";
  const JointLaneCounters c = lane.counters();
  EXPECT_EQ(c.missing_commands, 1u);
  EXPECT_EQ(c.late_commands, 1u);
  EXPECT_EQ(c.duplicate_commands, 1u);
}

// Real time: the n-th missing period in a row applies planned[n − 1] of the
// last accepted command, past its plan the plan's last value; the periods are
// counted and flagged missing all the same, and the next command that lands
// is applied as it is. A command without a plan (a ROS 2 effort) is held.
TEST(JointLane, MissingCommandsPlayThePlannedTorquesThenHoldTheLast) {
  JointLane lane = MakeLane();  // 5 ms timeout: up to 5 missing periods before the safe state
  wire::JointState s;
  lane.StartDisarmed(0);
  std::int64_t now = 0;
  GateCommand planned = Answer(0, 1.0);
  planned.planned_periods = 3;
  planned.planned_torque_nm = {0.8, 0.2, -0.4};
  for (int k = 0; k < 3; ++k) {  // arm; the third command carries the plan
    lane.FillState(s, now);
    GateCommand cmd = k == 2 ? planned : Answer(0, 2.0);
    cmd.answers_sequence = lane.sequence();
    ASSERT_TRUE(lane.OfferRealtime(cmd));
    now += kMs;
    lane.CloseWindow(now, false);
    lane.Step();
  }
  lane.FillState(s, now);
  EXPECT_DOUBLE_EQ(s.commanded_torque_nm(), 1.0);
  const double expected[] = {0.8, 0.2, -0.4, -0.4, -0.4};
  for (const double torque : expected) {
    now += kMs;
    ASSERT_EQ(lane.CloseWindow(now, false), SafetyTransition::kNone);  // no command came
    lane.Step();
    lane.FillState(s, now);
    EXPECT_DOUBLE_EQ(s.commanded_torque_nm(), torque);
    EXPECT_NE(s.fault_flags() & wire::kFaultCommandMissing, 0u);
  }
  EXPECT_EQ(lane.counters().missing_commands, 5u);
  EXPECT_EQ(lane.gate().plan_period(), 5u);
  // An answer lands again: applied as sent, the run of missing ones is over.
  ASSERT_TRUE(lane.OfferRealtime(Answer(lane.sequence(), 0.1)));
  now += kMs;
  lane.CloseWindow(now, false);
  lane.Step();
  lane.FillState(s, now);
  EXPECT_DOUBLE_EQ(s.commanded_torque_nm(), 0.1);
  EXPECT_EQ(lane.gate().plan_period(), 0u);
  // Without a plan the next missing period holds it.
  now += kMs;
  lane.CloseWindow(now, false);
  lane.Step();
  lane.FillState(s, now);
  EXPECT_DOUBLE_EQ(s.commanded_torque_nm(), 0.1);
  EXPECT_EQ(lane.counters().missing_commands, 6u);
}

TEST(JointLane, EachLaneSimulatesItsOwnJoint) {
  core::JointParams heavy;
  heavy.inertia_kg_m2 *= 4.0;
  JointLane a = MakeLane();
  JointLane b = MakeLane(heavy);
  wire::JointState sa;
  wire::JointState sb;
  for (int k = 0; k < 20; ++k) {
    a.FillState(sa, 0);
    b.FillState(sb, 0);
    a.OfferLockstep(Answer(a.sequence(), 3.0));
    b.OfferLockstep(Answer(b.sequence(), 3.0));
    a.Step();
    b.Step();
  }
  a.FillState(sa, 0);
  b.FillState(sb, 0);
  EXPECT_GT(std::abs(sa.true_position_rad()), 1.5 * std::abs(sb.true_position_rad()));
  EXPECT_TRUE(a.finished() == false && a.cycles() == 50u);
}

TEST(JointLane, BadSafetyParametersAreAConfigError) {
  SafetyParams safety;
  safety.rearm_after_commands = 0;
  EXPECT_THROW(JointLane(Scenario(), core::JointParams{}, "j1", kLane, safety), core::ConfigError);
}

TEST(RosEffortCommand, WrongSizeNotFiniteAndTooOldAreRefusedInThatOrder) {
  const double two[2] = {0.1, -0.2};
  const double nan_and_one[2] = {std::numeric_limits<double>::quiet_NaN(), 0.1};
  const std::int64_t timeout = 20 * kMs;
  EXPECT_EQ(CheckRosCommand(two, 2, 2, 0, timeout), RosCommandVerdict::kAccept);
  EXPECT_EQ(CheckRosCommand(two, 2, 2, timeout, timeout), RosCommandVerdict::kAccept);
  EXPECT_EQ(CheckRosCommand(two, 1, 2, 0, timeout), RosCommandVerdict::kWrongSize);
  EXPECT_EQ(CheckRosCommand(two, 2, 3, 0, timeout), RosCommandVerdict::kWrongSize);
  EXPECT_EQ(CheckRosCommand(nan_and_one, 2, 2, 0, timeout), RosCommandVerdict::kNotFinite);
  EXPECT_EQ(CheckRosCommand(nan_and_one, 1, 2, 0, timeout), RosCommandVerdict::kWrongSize);
  EXPECT_EQ(CheckRosCommand(two, 2, 2, timeout + 1, timeout), RosCommandVerdict::kTooOld);
  EXPECT_EQ(CheckRosCommand(nan_and_one, 2, 2, timeout + 1, timeout),
            RosCommandVerdict::kNotFinite);
  EXPECT_STREQ(RosCommandVerdictName(RosCommandVerdict::kTooOld), "older than the command timeout");
}

TEST(JointLane, ACommandRefusedBeforeTheGateIsCountedFlaggedAndBreaksTheReArm) {
  JointLane lane = MakeLane();
  lane.StartDisarmed(0);
  wire::JointState s;
  for (std::uint64_t k = 0; k < 2; ++k) {  // two of the three on-time commands
    lane.FillState(s, 0);
    lane.OfferRealtime(Answer(k, 0.1));
    lane.CloseWindow(static_cast<std::int64_t>(k) * kMs, false);
    lane.Step();
  }
  lane.FillState(s, 0);
  lane.Reject();  // e.g. a ROS 2 effort array of the wrong size
  EXPECT_EQ(lane.CloseWindow(2 * kMs, false), SafetyTransition::kNone);
  EXPECT_TRUE(lane.gate().safe()) << "the streak starts over";
  lane.Step();
  lane.FillState(s, 0);
  EXPECT_NE(s.fault_flags() & wire::kFaultCommandRejectedLastCycle, 0u);
  EXPECT_EQ(lane.counters().rejected_commands, 1u);
  EXPECT_EQ(lane.counters().applied_commands, 2u);
}

}  // namespace
}  // namespace stiction::joint
