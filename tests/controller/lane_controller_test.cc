// The lane controller without DDS: restarts by the state writer's identity,
// repeats, the torque limit as anti-windup, and the bumpless re-entry after
// the joint's safe state, the delay-degraded mode for late commands. Closed
// loops run against core's own joint plant.
#include "stiction/controller/lane_controller.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "lane_test_support.h"
#include "stiction/config/config_files.h"
#include "stiction/core/compensator.h"
#include "stiction/core/compensator_params.h"
#include "stiction/core/errors.h"
#include "stiction/core/joint.h"
#include "stiction/core/model_compensator.h"
#include "stiction/core/srwnn.h"
#include "stiction/joint/command_gate.h"

namespace stiction::controller {
namespace {

using test::kLimit;
using test::kTs;
using test::Make;
using test::PaperSine;
using test::Pd;

LaneStateSample State(std::uint64_t k, double position, std::uint64_t source = 7) {
  LaneStateSample s;
  s.sequence = k;
  s.measured_position_rad = position;
  s.source_id = source;
  return s;
}

TEST(LaneController, AnswersEachNewStateOnceAndRepeatsAResentOne) {
  LaneController lane = Make(Pd());
  const LaneAnswer first = lane.Update(State(0, 0.0));
  EXPECT_EQ(first.action, LaneAction::kAnswer);
  const LaneAnswer second = lane.Update(State(1, 0.0));
  ASSERT_EQ(second.action, LaneAction::kAnswer);
  const LaneAnswer repeat = lane.Update(State(1, 0.0));
  EXPECT_EQ(repeat.action, LaneAction::kRepeat);
  EXPECT_EQ(repeat.answers_sequence, 1u);
  EXPECT_EQ(repeat.torque_nm, second.torque_nm);
  EXPECT_EQ(lane.counters().answered, 2u);
  EXPECT_EQ(lane.counters().repeated, 1u);
  EXPECT_EQ(lane.Update(State(0, 0.0)).action, LaneAction::kIgnore);  // out of order
  EXPECT_EQ(lane.Update(State(5, 0.0)).action, LaneAction::kAnswer);
  EXPECT_EQ(lane.counters().skipped, 3u);  // 2, 3, 4 were never seen
}

TEST(LaneController, ANewStateWriterIsARestartedJointWhateverItsSequence) {
  LaneController lane = Make(Pd());
  for (std::uint64_t k = 0; k < 600; ++k) lane.Update(State(k, 0.0, 11));
  // The new joint run starts at 0, below the last answered sequence.
  EXPECT_EQ(lane.Update(State(0, 0.0, 22)).action, LaneAction::kAnswer);
  EXPECT_EQ(lane.counters().restarts, 1u);
  // A late sample of the replaced run is ignored, not taken for a restart.
  EXPECT_EQ(lane.Update(State(600, 0.0, 11)).action, LaneAction::kIgnore);
  EXPECT_EQ(lane.counters().restarts, 1u);
  EXPECT_EQ(lane.Update(State(1, 0.0, 22)).action, LaneAction::kAnswer);
  // The first state from the first writer is not a restart.
  LaneController fresh = Make(Pd());
  fresh.Update(State(0, 0.0, 99));
  EXPECT_EQ(fresh.counters().restarts, 0u);
}

TEST(LaneController, TheFinalStateEndsTheRun) {
  LaneController lane = Make(Pd(), 10);
  EXPECT_EQ(lane.Update(State(9, 0.0)).action, LaneAction::kAnswer);
  EXPECT_EQ(lane.Update(State(10, 0.0)).action, LaneAction::kFinished);
}

TEST(LaneController, CommandsStayWithinTheTorqueLimit) {
  LaneController lane = Make(Pd());
  lane.Update(State(0, 0.0));
  // 0.5 rad of error: kv·Λ·e = 100 N·m.
  const LaneAnswer a = lane.Update(State(1, -0.5));
  EXPECT_TRUE(a.clamped);
  EXPECT_DOUBLE_EQ(a.torque_nm, kLimit);
  EXPECT_GT(a.output.torque_nm, 2.0 * kLimit);  // what the joint's gate would reject
  EXPECT_EQ(lane.counters().clamped, 1u);
}

LaneStateSample Stamped(std::uint64_t k, double time_s, double position) {
  LaneStateSample s = State(k, position);
  s.time_s = time_s;
  return s;
}

TEST(LaneController, AStampedStreamTracksItsOwnTimeAndDifferencesOverTheRealInterval) {
  LaneController lane = Make(Pd(40.0, 5.0));
  const core::Trajectory reference(PaperSine());
  lane.Update(Stamped(0, 0.0, 0.0));
  // 4 ms later (an irregular robot: not one servo period), sequence 1.
  const double t = 0.004;
  const double position = -1e-3;
  const LaneAnswer a = lane.Update(Stamped(1, t, position));
  ASSERT_EQ(a.action, LaneAction::kAnswer);
  EXPECT_EQ(a.desired.position_rad, reference.At(t).position_rad);  // θd(t), not θd(1·Ts)
  const double e0 = reference.At(0.0).position_rad - 0.0;
  const double e1 = reference.At(t).position_rad - position;
  const double expected = 40.0 * ((e1 - e0) / t + 5.0 * e1);  // ė over the real 4 ms
  EXPECT_NEAR(a.output.torque_nm, expected, 1e-9);            // (beyond the 10 N·m limit)
  EXPECT_EQ(lane.counters().skipped, 0u);
}

TEST(LaneController, AStampedStateNotAfterThePreviousOneIsIgnored) {
  LaneController lane = Make(Pd());
  lane.Update(Stamped(0, 0.010, 0.0));
  EXPECT_EQ(lane.Update(Stamped(1, 0.010, 0.0)).action, LaneAction::kIgnore);
  EXPECT_EQ(lane.Update(Stamped(2, 0.009, 0.0)).action, LaneAction::kIgnore);
  EXPECT_EQ(lane.Update(Stamped(3, 0.011, 0.0)).action, LaneAction::kAnswer);
  EXPECT_EQ(lane.counters().ignored, 2u);
}

TEST(LaneController, AStampedStreamEndsAtTheScenarioDuration) {
  LaneController lane = Make(Pd(), 10);  // 10 cycles of 1 ms
  EXPECT_EQ(lane.Update(Stamped(0, 0.0, 0.0)).action, LaneAction::kAnswer);
  EXPECT_EQ(lane.Update(Stamped(1, 0.008, 0.0)).action, LaneAction::kAnswer);
  EXPECT_EQ(lane.Update(Stamped(2, 0.010, 0.0)).action, LaneAction::kFinished);
}

TEST(RecoveryParams, ValidateNamesTheField) {
  RecoveryParams p;
  p.time_constant_s = 0.0;
  try {
    p.Validate();
    FAIL() << "no error";
  } catch (const core::ValidationError& e) {
    EXPECT_EQ(e.key(), "recovery.time_constant_s");
  }
}

// A closed loop of LaneController and core's plant in which the joint is in
// its safe state (applies zero torque) from `outage_from_s` for `outage_s`,
// then applies commands again. Returns the peak |τ| commanded in the 0.5 s
// after re-entry, and the peak |e| over the last second.
struct Outage {
  double peak_torque_during_nm{0.0};  // commanded while safe (the joint applies none of it)
  double peak_torque_after_nm{0.0};
  double peak_error_end_rad{0.0};
  double error_at_reentry_rad{0.0};
  double weight_norm_before{0.0};
  double weight_norm_after{0.0};
};

Outage RunOutage(std::unique_ptr<core::Compensator> compensator, double outage_from_s,
                 double outage_s, double total_s) {
  core::JointParams joint;  // the nominal joint (DESIGN.md)
  core::JointPlant plant(joint, {}, {}, 1);
  const auto cycles = static_cast<std::uint64_t>(std::llround(total_s / kTs));
  LaneController lane(std::move(compensator), PaperSine(), kTs, cycles, kLimit, RecoveryParams{});
  const core::Trajectory trajectory(PaperSine());
  Outage o;
  bool previous_safe = false;
  for (std::uint64_t k = 0; k < cycles; ++k) {
    const double t = static_cast<double>(k) * kTs;
    const bool safe = t >= outage_from_s && t < outage_from_s + outage_s;
    LaneStateSample s = State(k, plant.MeasurePosition());
    s.safe_state = safe;
    s.torque_saturated = plant.state().torque_saturated;
    const LaneAnswer a = lane.Update(s);
    const double error = trajectory.At(t).position_rad - plant.state().position_rad;
    if (previous_safe && !safe) o.error_at_reentry_rad = std::abs(error);
    if (safe) o.peak_torque_during_nm = std::max(o.peak_torque_during_nm, std::abs(a.torque_nm));
    if (!safe && t >= outage_from_s + outage_s && t < outage_from_s + outage_s + 0.5) {
      o.peak_torque_after_nm = std::max(o.peak_torque_after_nm, std::abs(a.torque_nm));
    }
    if (t >= total_s - 1.0) o.peak_error_end_rad = std::max(o.peak_error_end_rad, std::abs(error));
    if (std::abs(t - outage_from_s) < 0.5 * kTs) o.weight_norm_before = a.output.weight_norm;
    if (std::abs(t - (outage_from_s + outage_s)) < 0.5 * kTs) {
      o.weight_norm_after = a.output.weight_norm;
    }
    plant.Step(safe ? 0.0 : a.torque_nm, kTs);  // the joint applies what its gate lets through
    previous_safe = safe;
  }
  return o;
}

// The PD-type law's own step at the same error, without the re-entry path:
// kv·(ė + Λe) with ė = 0, the least a plain law would command.
TEST(LaneController, ReEntryAfterASafeStateHasNoTorqueStep) {
  // 2 s without torque while θd moves on: friction holds the joint at the
  // top of the sine, 0.075 rad from where θd is at re-entry.
  const Outage o = RunOutage(Pd(), 1.5, 2.0, 7.0);
  ASSERT_GT(o.error_at_reentry_rad, 0.05);
  const double plain_step_nm = 40.0 * 5.0 * o.error_at_reentry_rad;
  EXPECT_LT(o.peak_torque_after_nm, 0.5 * plain_step_nm)
      << "re-entry commanded " << o.peak_torque_after_nm << " N·m; a plain PD step is "
      << plain_step_nm;
  EXPECT_LT(o.peak_torque_after_nm, kLimit);
  std::printf(
      "[ measured ] re-entry at %.4f rad error: peak |τ| %.3f N·m in 0.5 s (plain PD "
      "step %.3f N·m), peak |e| over the last second %.3e rad\n",
      o.error_at_reentry_rad, o.peak_torque_after_nm, plain_step_nm, o.peak_error_end_rad);
  // Back on the trajectory: the paper's PD peak error is 4.9e-3 rad.
  EXPECT_LT(o.peak_error_end_rad, 6e-3);
}

std::unique_ptr<core::Compensator> ShippedCompensator(const std::string& file) {
  return core::MakeCompensator(
      config::LoadCompensatorFile(std::string(STICTION_CONFIG_DIR) + "/compensators/" + file));
}

// A short outage (15 ms, as a 20 ms controller stall gives in real time):
// the reference jumps onto the joint at its first safe state, and ė must not
// be differenced across that jump (seen over DDS: a one-cycle −e/Ts spike to
// the 10 N·m limit, which the SRWNN's recurrent states carried past the
// re-arm, 4.7–6.3× its in-process peak error). Every lane of the paper: no
// command beyond its normal range, the same tracking afterwards.
TEST(LaneController, AShortOutageCommandsNoSpikeAndTracksAsBefore) {
  for (const char* file :
       {"pd.yaml", "srwnn.yaml", "srwnn_paper.yaml", "srwnn_tuned.yaml", "pd_robust.yaml"}) {
    SCOPED_TRACE(file);
    const Outage none = RunOutage(ShippedCompensator(file), 8.0, 0.0, 18.0);
    const Outage o = RunOutage(ShippedCompensator(file), 8.0, 0.015, 18.0);
    std::printf(
        "[ measured ] %s, 15 ms outage at 8 s: peak |τ| during %.3f N·m, after %.3f N·m; peak |e| "
        "over 17–18 s %.3e rad (no outage %.3e)\n",
        file, o.peak_torque_during_nm, o.peak_torque_after_nm, o.peak_error_end_rad,
        none.peak_error_end_rad);
    EXPECT_LT(o.peak_torque_during_nm, 2.0);
    EXPECT_LT(o.peak_torque_after_nm, 2.0);
    EXPECT_LT(o.peak_error_end_rad, 1.5 * none.peak_error_end_rad);
  }
}

TEST(LaneController, SrwnnWeightsDoNotWindUpDuringAnOutage) {
  const Outage o = RunOutage(ShippedCompensator("srwnn_tuned.yaml"), 6.0, 1.0, 12.0);
  ASSERT_GT(o.weight_norm_before, 0.0);
  EXPECT_DOUBLE_EQ(o.weight_norm_after, o.weight_norm_before);
  EXPECT_LT(o.peak_torque_after_nm, kLimit);
  EXPECT_LT(o.peak_error_end_rad, 6e-3);
}

// Each fault flag the joint puts on its state stops the weight law for as
// long as it is set: weights before and after 1 s of such states.
TEST(LaneController, EachFaultFlagFreezesTheSrwnnWeights) {
  for (const char* flag : {"safe_state", "command_rejected", "torque_saturated"}) {
    LaneController lane = Make(ShippedCompensator("srwnn_tuned.yaml"));
    const core::Trajectory trajectory(PaperSine());
    double norm_before = 0.0;
    double norm_after = 0.0;
    for (std::uint64_t k = 0; k < 3000; ++k) {
      const double t = static_cast<double>(k) * kTs;
      // The joint lags θd by 10 % (an error to learn from), and stands still
      // while flagged.
      const bool flagged = k >= 1000 && k < 2000;
      LaneStateSample s = State(k, 0.9 * trajectory.At(flagged ? 1.0 : t).position_rad);
      s.safe_state = flagged && std::string(flag) == "safe_state";
      s.command_rejected = flagged && std::string(flag) == "command_rejected";
      s.torque_saturated = flagged && std::string(flag) == "torque_saturated";
      const LaneAnswer a = lane.Update(s);
      if (k == 1000) norm_before = a.output.weight_norm;
      if (k == 1999) norm_after = a.output.weight_norm;
      if (k == 2999) {
        EXPECT_NE(a.output.weight_norm, norm_after) << flag << ": adapts again";
      }
    }
    EXPECT_GT(norm_before, 0.0) << flag;
    EXPECT_EQ(norm_after, norm_before) << flag;
    EXPECT_EQ(lane.counters().not_applied, std::string(flag) == "torque_saturated" ? 0u : 1000u)
        << flag;
  }
}

// A resent state gets the answer it got before, and the compensator is not
// stepped again: the answers after it are those of a run without the resend.
TEST(LaneController, ARepeatedAnswerDoesNotStepTheCompensatorAgain) {
  LaneController resent = Make(ShippedCompensator("srwnn_tuned.yaml"));
  LaneController plain = Make(ShippedCompensator("srwnn_tuned.yaml"));
  const core::Trajectory trajectory(PaperSine());
  for (std::uint64_t k = 0; k < 400; ++k) {
    // The joint lags θd by 10 %: an error the weight law learns from.
    const LaneStateSample s =
        State(k, 0.9 * trajectory.At(static_cast<double>(k) * kTs).position_rad);
    const LaneAnswer a = resent.Update(s);
    const LaneAnswer b = plain.Update(s);
    ASSERT_EQ(a.torque_nm, b.torque_nm) << "state " << k;
    ASSERT_EQ(a.output.weight_norm, b.output.weight_norm) << "state " << k;
    if (k % 50 == 10) {
      const LaneAnswer again = resent.Update(s);
      ASSERT_EQ(again.action, LaneAction::kRepeat);
      EXPECT_EQ(again.answers_sequence, k);
      EXPECT_EQ(again.torque_nm, a.torque_nm);
      EXPECT_EQ(again.output.weight_norm, a.output.weight_norm);
    }
  }
  EXPECT_GT(plain.counters().answered, 0u);
  EXPECT_EQ(resent.counters().answered, plain.counters().answered);
  EXPECT_EQ(resent.counters().repeated, 8u);
  EXPECT_EQ(plain.counters().repeated, 0u);
}

// The final state is not answered, and a resend of it is not a repeat.
TEST(LaneController, TheFinalStateIsNotAnsweredNorRepeated) {
  LaneController lane = Make(Pd(), 10);
  for (std::uint64_t k = 0; k < 10; ++k) lane.Update(State(k, 0.0));
  EXPECT_EQ(lane.Update(State(10, 0.0)).action, LaneAction::kFinished);
  EXPECT_EQ(lane.Update(State(10, 0.0)).action, LaneAction::kFinished);
  EXPECT_EQ(lane.counters().answered, 10u);
  EXPECT_EQ(lane.counters().repeated, 0u);
}

// What the joint did with the previous command, counted apart: not applied
// (safe state, rejected) or held (an older command, missing or late).
TEST(LaneController, NotAppliedAndHeldCommandsAreCountedApart) {
  LaneController lane = Make(Pd());
  std::uint64_t k = 0;
  const auto update = [&](void (*flag)(LaneStateSample&)) {
    LaneStateSample s = State(k++, 0.0);
    flag(s);
    return lane.Update(s).action;
  };
  EXPECT_EQ(update([](LaneStateSample&) {}), LaneAction::kAnswer);
  EXPECT_EQ(update([](LaneStateSample& s) { s.safe_state = true; }), LaneAction::kAnswer);
  EXPECT_EQ(update([](LaneStateSample& s) { s.command_rejected = true; }), LaneAction::kAnswer);
  EXPECT_EQ(update([](LaneStateSample& s) { s.command_missing = true; }), LaneAction::kAnswer);
  EXPECT_EQ(update([](LaneStateSample& s) { s.command_late = true; }), LaneAction::kAnswer);
  EXPECT_EQ(update([](LaneStateSample& s) {
              s.safe_state = true;
              s.command_missing = true;
            }),
            LaneAction::kAnswer);
  EXPECT_EQ(lane.counters().answered, 6u);
  EXPECT_EQ(lane.counters().not_applied, 3u);  // safe twice, rejected once
  EXPECT_EQ(lane.counters().held, 2u);         // missing, late (not when also safe)
  EXPECT_EQ(lane.counters().reentries, 2u);    // each first safe state of an outage
}

std::unique_ptr<core::Compensator> ModelWithTheJointsOwnFriction() {
  core::ModelCompensatorParams p;  // model_lugre.yaml's gains, the nominal joint's friction
  p.feedback.kv_nm_s_rad = 40.0;
  p.feedback.lambda_per_s = 5.0;
  p.inertia_kg_m2 = 0.02;
  p.friction = core::JointParams{}.friction;
  return std::make_unique<core::ModelCompensator>(p);
}

using MakeCompensator = std::function<std::unique_ptr<core::Compensator>()>;

struct LateRun {
  double peak_error_rad{0.0};        // |θd − θ| from the first late cycle for 1.5 s
  double peak_torque_nm{0.0};        // |τ| commanded in the same window
  double peak_error_clean_rad{0.0};  // the same window of a run without late commands
};

// What the joint's gate takes of an answer (the fields the controller node
// writes into wire::TorqueCommand). `with_plan` false: the planned-torque
// horizon is not sent (planned_periods = 0), the joint holds τ.
joint::GateCommand GateCommandOf(const LaneAnswer& a, bool with_plan) {
  joint::GateCommand cmd;
  cmd.lane_id = 1;
  cmd.answers_sequence = a.answers_sequence;
  cmd.torque_nm = a.torque_nm;
  cmd.planned_periods = with_plan ? static_cast<std::uint32_t>(a.planned_periods) : 0U;
  cmd.planned_torque_nm = a.planned_torque_nm;
  return cmd;
}

// Real time, as the joint applies commands, through the joint's own command
// gate (joint::CommandGate::CloseWindow, the rule the joint node runs): for
// `cycles` cycles from t = `from_s` every answer lands `delay` periods late
// (the joint applies the one answering state k − delay and flags
// command_late), or with `delay` = 0 none arrives: the gate flags
// command_missing and plays the last applied command's planned torques (with
// `with_plan` false: holds its torque, the zero-order hold).
LateRun RunLate(const MakeCompensator& make, const RecoveryParams& recovery, double from_s,
                int cycles, int delay, bool with_plan = true) {
  LateRun r;
  for (const bool late_pass : {false, true}) {
    core::JointPlant plant(core::JointParams{}, {}, {}, 1);
    LaneController lane(make(), PaperSine(), kTs, 9000, kLimit, recovery);
    // Armed from the start, and never timed out: only the burst is studied.
    joint::CommandGate gate({1, kLimit, std::int64_t{1} << 60, 1});
    const core::Trajectory trajectory(PaperSine());
    const auto k0 = static_cast<std::uint64_t>(std::llround(from_s / kTs));
    const std::uint64_t k1 = late_pass ? k0 + static_cast<std::uint64_t>(cycles) : k0;
    std::vector<joint::GateCommand> answers;
    double peak_error = 0.0;
    for (std::uint64_t k = 0; k < 9000; ++k) {
      const double t = static_cast<double>(k) * kTs;
      const bool late = k >= k0 && k < k1;
      LaneStateSample s = State(k, plant.MeasurePosition());
      // The state says what the gate did with the previous window.
      s.command_late = gate.late_this_cycle();
      s.command_missing = gate.missing_this_cycle();
      s.torque_saturated = plant.state().torque_saturated;
      gate.NextCycle();
      const LaneAnswer a = lane.Update(s);
      answers.push_back(GateCommandOf(a, with_plan));
      const auto now_ns = static_cast<std::int64_t>(k) * 1'000'000;
      if (!late) {
        gate.CloseWindow(&answers.back(), k, now_ns, false);
      } else if (delay > 0) {
        gate.CloseWindow(&answers[answers.size() - 1 - static_cast<std::size_t>(delay)], k, now_ns,
                         false);
      } else {
        gate.CloseWindow(nullptr, k, now_ns, false);
      }
      if (t >= from_s && t < from_s + 1.5) {
        peak_error = std::max(peak_error,
                              std::abs(trajectory.At(t).position_rad - plant.state().position_rad));
        if (late_pass) r.peak_torque_nm = std::max(r.peak_torque_nm, std::abs(a.torque_nm));
      }
      plant.Step(gate.TorqueToApply(), kTs);
    }
    (late_pass ? r.peak_error_rad : r.peak_error_clean_rad) = peak_error;
  }
  return r;
}

std::vector<std::pair<std::string, MakeCompensator>> PaperLanesWithAFeedforward() {
  return {{"pd", [] { return Pd(); }},
          {"model", [] { return ModelWithTheJointsOwnFriction(); }},
          {"srwnn-tuned", [] { return ShippedCompensator("srwnn_tuned.yaml"); }}};
}

// One period of extra loop delay, held for a second across the velocity
// reversal at t = 4.5 s (a controller whose answers keep missing the window
// by a little): with kv at its shipped value every lane oscillates at the
// torque limit (the mode off: delay_gain_scale = 1); in the delay-degraded
// mode every lane stays well inside it and tracks.
TEST(LaneController, ASustainedLatePeriodIsStableInTheDegradedMode) {
  RecoveryParams off;
  off.delay_gain_scale = 1.0;
  for (const auto& [name, make] : PaperLanesWithAFeedforward()) {
    SCOPED_TRACE(name);
    for (const int delay : {1, 2}) {
      const LateRun without = RunLate(make, off, 4.4, 1000, delay);
      const LateRun with = RunLate(make, RecoveryParams{}, 4.4, 1000, delay);
      std::printf(
          "[ measured ] %s, commands %d period(s) late for 1 s from 4.4 s: kv as shipped "
          "peak |e| %.3e rad, peak |τ| %.2f N·m; degraded mode peak |e| %.3e rad, peak |τ| %.2f "
          "N·m; no late commands %.3e rad\n",
          name.c_str(), delay, without.peak_error_rad, without.peak_torque_nm, with.peak_error_rad,
          with.peak_torque_nm, with.peak_error_clean_rad);
      EXPECT_GE(without.peak_torque_nm, 0.99 * kLimit) << "the shipped gain held the delay";
      EXPECT_LT(with.peak_torque_nm, 0.3 * kLimit);
    }
  }
}

// Bursts of late or missing commands (a joint catching up after a late
// wake-up races through cycles without waiting for answers; seen over DDS:
// 2–19 in a row) at and after the reversal: bounded torque, and no lasting
// damage once the answers land on time again. Missing commands: the joint
// plays the last command's planned torques; pd and srwnn-tuned plan nothing
// (the joint holds, as a drive does), the model lane's plan carries its
// friction feedforward across the reversal.
TEST(LaneController, BurstsOfLateOrMissingCommandsAtAReversalStayBounded) {
  for (const auto& [name, make] : PaperLanesWithAFeedforward()) {
    SCOPED_TRACE(name);
    for (const double at : {4.5, 4.55}) {
      for (const int delay : {0, 1, 2}) {
        const LateRun r = RunLate(make, RecoveryParams{}, at, 19, delay);
        std::printf(
            "[ measured ] %s, 19 commands %s from %.2f s: peak |e| %.3e rad (none %.3e), peak "
            "|τ| %.2f N·m\n",
            name.c_str(),
            delay == 0   ? "missing"
            : delay == 1 ? "1 period late"
                         : "2 periods late",
            at, r.peak_error_rad, r.peak_error_clean_rad, r.peak_torque_nm);
        EXPECT_LT(r.peak_torque_nm, 0.3 * kLimit);
        if (delay == 0) {
          const LateRun held = RunLate(make, RecoveryParams{}, at, 19, 0, false);
          std::printf(
              "[ measured ] %s, 19 commands missing from %.2f s, the joint holding τ (no "
              "planned-torque horizon): peak |e| %.3e rad\n",
              name.c_str(), at, held.peak_error_rad);
          if (name == "model") {
            // The model lane plans (the friction feedforward on the planned
            // reference), so a burst at the reversal costs it nothing: measured
            // 3.614e-6 / 3.621e-6 rad against 3.621e-6 without the burst, and
            // 1.412e-5 / 9.416e-5 rad holding τ (4.50 / 4.55 s). Bound: 1.5×
            // the clean peak, a margin over the measured 1.00×; the hold is
            // more than 3× (the bound could fail).
            EXPECT_LT(r.peak_error_rad, 1.5 * r.peak_error_clean_rad);
            EXPECT_GT(held.peak_error_rad, 3.0 * r.peak_error_clean_rad);
          }
        }
      }
    }
  }
}

TEST(RecoveryParams, DelayGainScaleIsAFractionOfKv) {
  RecoveryParams p;
  p.delay_gain_scale = 1.5;
  EXPECT_THROW(p.Validate(), core::ValidationError);
  p.delay_gain_scale = 0.0;
  EXPECT_THROW(p.Validate(), core::ValidationError);
  p = RecoveryParams{};
  p.delay_trigger_states = 9;
  EXPECT_THROW(p.Validate(), core::ValidationError);
}

// One late command now and then (a busy host) leaves kv as it is, and so do
// missing ones; three late in the last eight states lower it.
TEST(LaneController, AnIsolatedLateCommandLeavesKvAlone) {
  LaneController lane = Make(Pd());
  for (std::uint64_t k = 0; k < 40; ++k) {
    LaneStateSample s = State(k, 0.0);
    s.command_late = k % 4 == 1;  // every fourth: 2 of any 8
    lane.Update(s);
    EXPECT_EQ(lane.feedback_gain_scale(), 1.0) << k;
  }
  for (std::uint64_t k = 40; k < 60; ++k) {  // held commands (lost packets): kv stays
    LaneStateSample s = State(k, 0.0);
    s.command_missing = true;
    lane.Update(s);
    EXPECT_EQ(lane.feedback_gain_scale(), 1.0) << k;
  }
  for (std::uint64_t k = 60; k < 63; ++k) {
    LaneStateSample s = State(k, 0.0);
    s.command_late = true;
    lane.Update(s);
  }
  EXPECT_EQ(lane.feedback_gain_scale(), RecoveryParams{}.delay_gain_scale);
  EXPECT_GT(lane.counters().degraded, 0u);
}

}  // namespace
}  // namespace stiction::controller
