// The joint's command gate: which wire commands are applied, which are
// rejected (counted, never applied), the safe state and the re-arm rule.

#include "stiction/joint/command_gate.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>

namespace stiction::joint {
namespace {

constexpr std::uint32_t kLane = 7;
constexpr double kLimitNm = 10.0;
constexpr std::int64_t kTimeoutNs = 20'000'000;  // 20 ms
constexpr std::int64_t kPeriodNs = 1'000'000;    // 1 ms

CommandGateParams Params() { return {kLane, kLimitNm, kTimeoutNs, 10}; }

GateCommand Cmd(std::uint64_t answers, double torque_nm, std::uint32_t lane = kLane) {
  return {lane, answers, torque_nm};
}

// A gate that has applied a command answering state 5 with 1.5 N·m.
CommandGate GateHolding5() {
  CommandGate gate(Params());
  EXPECT_EQ(gate.Screen(Cmd(5, 1.5), 5), CommandVerdict::kAccept);
  gate.Apply(Cmd(5, 1.5));
  return gate;
}

// Screens `cmd` at current sequence 6 on a gate holding state 5's command and
// expects it rejected with `verdict`, counted, flagged and never applied.
void ExpectRejectedAndNotApplied(const GateCommand& cmd, CommandVerdict verdict) {
  CommandGate gate = GateHolding5();
  EXPECT_EQ(gate.Screen(cmd, 6), verdict) << CommandVerdictName(gate.Check(cmd, 6));
  EXPECT_EQ(gate.counters().rejected, 1u);
  EXPECT_EQ(gate.counters().applied, 1u);
  EXPECT_TRUE(gate.rejected_this_cycle());
  EXPECT_EQ(gate.held_torque_nm(), 1.5);
  EXPECT_EQ(gate.TorqueToApply(), 1.5);
}

TEST(CommandGate, AcceptsOnTimeCommandAndHoldsItsTorque) {
  CommandGate gate(Params());
  EXPECT_EQ(gate.Screen(Cmd(0, -2.25), 0), CommandVerdict::kAccept);
  gate.Apply(Cmd(0, -2.25));
  EXPECT_EQ(gate.held_torque_nm(), -2.25);
  EXPECT_EQ(gate.TorqueToApply(), -2.25);
  EXPECT_EQ(gate.counters().applied, 1u);
  EXPECT_EQ(gate.counters().rejected, 0u);
  EXPECT_FALSE(gate.rejected_this_cycle());
}

TEST(CommandGate, RejectsNanTorque) {
  ExpectRejectedAndNotApplied(Cmd(6, std::numeric_limits<double>::quiet_NaN()),
                              CommandVerdict::kNotFinite);
}

TEST(CommandGate, RejectsPositiveInfiniteTorque) {
  ExpectRejectedAndNotApplied(Cmd(6, std::numeric_limits<double>::infinity()),
                              CommandVerdict::kNotFinite);
}

TEST(CommandGate, RejectsNegativeInfiniteTorque) {
  ExpectRejectedAndNotApplied(Cmd(6, -std::numeric_limits<double>::infinity()),
                              CommandVerdict::kNotFinite);
}

TEST(CommandGate, RejectsTorqueBeyondTwiceTheLimit) {
  ExpectRejectedAndNotApplied(Cmd(6, std::nextafter(2.0 * kLimitNm, 100.0)),
                              CommandVerdict::kBeyondLimit);
  ExpectRejectedAndNotApplied(Cmd(6, -1e300), CommandVerdict::kBeyondLimit);
}

TEST(CommandGate, AcceptsSaturatedTorqueUpToTwiceTheLimit) {
  for (double torque : {1.5 * kLimitNm, -2.0 * kLimitNm, 2.0 * kLimitNm}) {
    SCOPED_TRACE(torque);
    CommandGate gate(Params());
    EXPECT_EQ(gate.Screen(Cmd(3, torque), 3), CommandVerdict::kAccept);
    gate.Apply(Cmd(3, torque));
    // The gate holds what was commanded; the plant clamps it to the limit.
    EXPECT_EQ(gate.TorqueToApply(), torque);
    EXPECT_EQ(gate.counters().rejected, 0u);
  }
}

TEST(CommandGate, RejectsStaleSequence) {
  ExpectRejectedAndNotApplied(Cmd(4, 3.0), CommandVerdict::kStale);
}

// Another torque for the state already answered: a second controller, not a repeat.
TEST(CommandGate, RejectsADifferentAnswerToTheSameState) {
  ExpectRejectedAndNotApplied(Cmd(5, 3.0), CommandVerdict::kStale);
}

// The controller repeats its answer when the lockstep joint resends a state
// (seen under TSan: the original answer arrived after the resend). The
// repeat is dropped and counted as a duplicate: no rejection, no fault flag.
TEST(CommandGate, ARepeatOfTheAppliedAnswerIsADuplicateNotARejection) {
  CommandGate gate = GateHolding5();
  EXPECT_EQ(gate.Screen(Cmd(5, 1.5), 6), CommandVerdict::kDuplicate);
  EXPECT_EQ(gate.counters().duplicates, 1u);
  EXPECT_EQ(gate.counters().rejected, 0u);
  EXPECT_EQ(gate.counters().applied, 1u);
  EXPECT_FALSE(gate.rejected_this_cycle());
  EXPECT_EQ(gate.TorqueToApply(), 1.5);
}

TEST(CommandGate, RejectsCommandAnsweringAStateNotYetPublished) {
  ExpectRejectedAndNotApplied(Cmd(7, 3.0), CommandVerdict::kFuture);
}

TEST(CommandGate, RejectsCommandFromAnotherLane) {
  ExpectRejectedAndNotApplied(Cmd(6, 3.0, kLane + 1), CommandVerdict::kOtherLane);
}

TEST(CommandGate, ChecksTheLaneBeforeTheTorque) {
  CommandGate gate(Params());
  EXPECT_EQ(gate.Check(Cmd(0, std::nan(""), 0), 0), CommandVerdict::kOtherLane);
}

TEST(CommandGate, FirstCommandMayAnswerState0) {
  CommandGate gate(Params());
  EXPECT_EQ(gate.Check(Cmd(0, 1.0), 0), CommandVerdict::kAccept);
  EXPECT_EQ(gate.Check(Cmd(1, 1.0), 0), CommandVerdict::kFuture);
}

TEST(CommandGate, RejectionsAreCountedAndTheFlagClearsNextCycle) {
  CommandGate gate = GateHolding5();
  gate.Screen(Cmd(6, std::nan("")), 6);
  gate.Screen(Cmd(6, 99.0), 6);
  gate.Screen(Cmd(2, 1.0), 6);
  EXPECT_EQ(gate.counters().rejected, 3u);
  EXPECT_TRUE(gate.rejected_this_cycle());
  gate.NextCycle();
  EXPECT_FALSE(gate.rejected_this_cycle());
  EXPECT_EQ(gate.counters().rejected, 3u);
  EXPECT_EQ(gate.held_torque_nm(), 1.5);
}

TEST(CommandGate, LockstepLateCommandIsCountedNotApplied) {
  CommandGate gate = GateHolding5();
  // Answers 6 while the joint is at 8 (accepted: newer than 5, not future).
  ASSERT_EQ(gate.Screen(Cmd(6, 4.0), 8), CommandVerdict::kAccept);
  gate.CountLateUnapplied();
  EXPECT_EQ(gate.counters().late, 1u);
  EXPECT_EQ(gate.held_torque_nm(), 1.5);
}

// Real time: drives cycles k = first..first+n-1 at 1 ms, each with an on-time
// command of `torque_nm`; returns the last transition.
SafetyTransition OnTimeCycles(CommandGate& gate, std::uint64_t first, int n, double torque_nm) {
  SafetyTransition last = SafetyTransition::kNone;
  for (int i = 0; i < n; ++i) {
    const std::uint64_t k = first + static_cast<std::uint64_t>(i);
    const GateCommand cmd = Cmd(k, torque_nm);
    EXPECT_EQ(gate.Screen(cmd, k), CommandVerdict::kAccept);
    last = gate.CloseWindow(&cmd, k, static_cast<std::int64_t>(k) * kPeriodNs, false);
    gate.NextCycle();
  }
  return last;
}

TEST(CommandGate, RealtimeStartsDisarmedAndArmsAfterTenOnTimeCommands) {
  CommandGate gate(Params());
  gate.StartDisarmed(0);
  EXPECT_TRUE(gate.safe());
  EXPECT_EQ(OnTimeCycles(gate, 0, 9, 2.0), SafetyTransition::kNone);
  EXPECT_TRUE(gate.safe());
  EXPECT_EQ(gate.TorqueToApply(), 0.0);
  EXPECT_EQ(OnTimeCycles(gate, 9, 1, 2.0), SafetyTransition::kArmed);
  EXPECT_FALSE(gate.safe());
  EXPECT_EQ(gate.TorqueToApply(), 2.0);
  EXPECT_EQ(gate.counters().safe_state_entries, 0u);
}

TEST(CommandGate, RealtimeEntersSafeStateOnlyAfterTheTimeout) {
  CommandGate gate(Params());
  gate.StartDisarmed(0);
  OnTimeCycles(gate, 0, 10, 2.0);  // armed; last valid command at 9 ms
  ASSERT_FALSE(gate.safe());
  const std::int64_t last_valid_ns = 9 * kPeriodNs;
  EXPECT_EQ(gate.CloseWindow(nullptr, 10, last_valid_ns + kTimeoutNs, false),
            SafetyTransition::kNone);
  EXPECT_FALSE(gate.safe());
  EXPECT_EQ(gate.TorqueToApply(), 2.0);  // zero-order hold while within the timeout
  EXPECT_TRUE(gate.missing_this_cycle());
  EXPECT_EQ(gate.CloseWindow(nullptr, 11, last_valid_ns + kTimeoutNs + 1, false),
            SafetyTransition::kEnteredSafeState);
  EXPECT_TRUE(gate.safe());
  EXPECT_TRUE(gate.controller_lost());
  EXPECT_EQ(gate.TorqueToApply(), 0.0);
  EXPECT_EQ(gate.counters().safe_state_entries, 1u);
  EXPECT_EQ(gate.counters().missing, 2u);
}

TEST(CommandGate, RealtimeLivelinessLossEntersSafeStateAtOnce) {
  CommandGate gate(Params());
  gate.StartDisarmed(0);
  OnTimeCycles(gate, 0, 10, 2.0);
  const GateCommand cmd = Cmd(10, 2.0);
  EXPECT_EQ(gate.CloseWindow(&cmd, 10, 10 * kPeriodNs, true), SafetyTransition::kEnteredSafeState);
  EXPECT_EQ(gate.TorqueToApply(), 0.0);
}

TEST(CommandGate, RealtimeRearmNeedsTenConsecutiveOnTimeCommands) {
  CommandGate gate(Params());
  gate.StartDisarmed(0);
  OnTimeCycles(gate, 0, 10, 2.0);
  ASSERT_EQ(gate.CloseWindow(nullptr, 10, 40 * kPeriodNs, false),
            SafetyTransition::kEnteredSafeState);
  gate.NextCycle();
  // 9 on time, then a rejected one breaks the run; 8 more are not enough.
  OnTimeCycles(gate, 41, 9, 3.0);
  EXPECT_EQ(gate.Screen(Cmd(50, std::nan("")), 50), CommandVerdict::kNotFinite);
  EXPECT_EQ(gate.fresh_streak(), 0);
  EXPECT_EQ(OnTimeCycles(gate, 50, 8, 3.0), SafetyTransition::kNone);
  EXPECT_TRUE(gate.safe());
  // A late command (it answers an older state) also breaks the run.
  const GateCommand late = Cmd(58, 3.0);
  ASSERT_EQ(gate.Screen(late, 59), CommandVerdict::kAccept);
  EXPECT_EQ(gate.CloseWindow(&late, 59, 59 * kPeriodNs, false), SafetyTransition::kNone);
  EXPECT_EQ(gate.fresh_streak(), 0);
  gate.NextCycle();
  EXPECT_EQ(OnTimeCycles(gate, 60, 9, 3.0), SafetyTransition::kNone);
  EXPECT_EQ(OnTimeCycles(gate, 69, 1, 3.5), SafetyTransition::kArmed);
  EXPECT_FALSE(gate.safe());
  EXPECT_EQ(gate.TorqueToApply(), 3.5);
  EXPECT_EQ(gate.counters().safe_state_entries, 1u);
}

TEST(CommandGate, RealtimeLateCommandIsAppliedButCountedAndBreaksTheStreak) {
  CommandGate gate(Params());
  gate.StartDisarmed(0);
  OnTimeCycles(gate, 0, 5, 2.0);
  const GateCommand late = Cmd(3, 2.0);  // older than the applied answer to 4: rejected
  EXPECT_EQ(gate.Screen(late, 5), CommandVerdict::kStale);
  GateCommand older = Cmd(5, 2.5);
  ASSERT_EQ(gate.Screen(older, 6), CommandVerdict::kAccept);
  EXPECT_EQ(gate.CloseWindow(&older, 6, 6 * kPeriodNs, false), SafetyTransition::kNone);
  EXPECT_EQ(gate.counters().late, 1u);
  EXPECT_TRUE(gate.late_this_cycle());
  EXPECT_EQ(gate.held_torque_nm(), 2.5);
  EXPECT_EQ(gate.fresh_streak(), 0);
}

// A plan is part of the command: a non-finite or too large planned torque,
// or more planned periods than the horizon holds, rejects the whole command.
TEST(CommandGate, ABadPlannedTorqueRejectsTheCommand) {
  GateCommand nan_plan = Cmd(6, 1.0);
  nan_plan.planned_periods = 3;
  nan_plan.planned_torque_nm = {1.0, std::numeric_limits<double>::quiet_NaN(), 1.0};
  ExpectRejectedAndNotApplied(nan_plan, CommandVerdict::kNotFinite);
  GateCommand too_long = Cmd(6, 1.0);
  too_long.planned_periods = core::kCommandHorizon + 1;
  ExpectRejectedAndNotApplied(too_long, CommandVerdict::kNotFinite);
  GateCommand beyond = Cmd(6, 1.0);
  beyond.planned_periods = 2;
  beyond.planned_torque_nm = {1.0, 2.5 * kLimitNm};
  ExpectRejectedAndNotApplied(beyond, CommandVerdict::kBeyondLimit);
  // Past planned_periods the entries are not part of the command.
  GateCommand unused = Cmd(6, 1.0);
  unused.planned_periods = 1;
  unused.planned_torque_nm = {1.0, std::numeric_limits<double>::quiet_NaN()};
  EXPECT_EQ(GateHolding5().Check(unused, 6), CommandVerdict::kAccept);
}

// A late answer to state j, applied at the close of state k's window, plays
// its plan k − j periods on (without a plan: its torque, as before), and
// missing periods after it go on along the same plan.
TEST(CommandGate, ALateAnswerPlaysItsPlanForThePeriodItLandsIn) {
  CommandGate gate(Params());
  GateCommand late = Cmd(5, 1.0);
  late.planned_periods = 3;
  late.planned_torque_nm = {0.9, 0.7, 0.4};
  gate.CloseWindow(&late, 7, kPeriodNs, false);
  EXPECT_TRUE(gate.late_this_cycle());
  EXPECT_EQ(gate.TorqueToApply(), 0.7);
  gate.CloseWindow(nullptr, 8, 2 * kPeriodNs, false);
  EXPECT_EQ(gate.TorqueToApply(), 0.4);
  GateCommand unplanned = Cmd(8, -1.0);
  gate.CloseWindow(&unplanned, 10, 3 * kPeriodNs, false);
  EXPECT_EQ(gate.TorqueToApply(), -1.0);
}

TEST(CommandGate, MissingCommandTorqueWalksThePlanThenHoldsItsLastValue) {
  GateCommand cmd = Cmd(6, 1.0);
  EXPECT_EQ(MissingCommandTorque(cmd, 1), 1.0) << "no plan: zero-order hold";
  EXPECT_EQ(MissingCommandTorque(cmd, 30), 1.0);
  cmd.planned_periods = 2;
  cmd.planned_torque_nm = {0.5, -0.25, 99.0};
  EXPECT_EQ(MissingCommandTorque(cmd, 0), 1.0);
  EXPECT_EQ(MissingCommandTorque(cmd, 1), 0.5);
  EXPECT_EQ(MissingCommandTorque(cmd, 2), -0.25);
  EXPECT_EQ(MissingCommandTorque(cmd, 3), -0.25) << "past the plan: its last value";
  EXPECT_EQ(MissingCommandTorque(cmd, 1000), -0.25);
}

}  // namespace
}  // namespace stiction::joint
