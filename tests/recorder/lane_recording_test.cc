#include "stiction/recorder/lane_recording.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdint>
#include <vector>

namespace stiction::recorder {
namespace {

using std::chrono::milliseconds;
using Clock = std::chrono::steady_clock;

wire::JointState State(std::uint64_t sequence, double position_rad = 0.0) {
  wire::JointState s;
  s.sequence(sequence);
  s.measured_position_rad(position_rad);
  return s;
}

wire::TorqueCommand Command(std::uint64_t answers) {
  wire::TorqueCommand c;
  c.answers_sequence(answers);
  return c;
}

wire::CompensatorDiagnostics Diagnostics(std::uint64_t answers) {
  wire::CompensatorDiagnostics d;
  d.answers_sequence(answers);
  return d;
}

// A lane with states 1..n and the answers to 1..answers.
LaneRecording Lane(std::uint64_t states, std::uint64_t answers) {
  LaneRecording lane;
  for (std::uint64_t k = 1; k <= states; ++k) lane.Add(State(k));
  for (std::uint64_t k = 1; k <= answers; ++k) {
    lane.Add(Command(k));
    lane.Add(Diagnostics(k));
  }
  return lane;
}

TEST(LaneRecording, KeepsSamplesInSequenceOrderAndDropsRepeats) {
  LaneRecording lane;
  EXPECT_TRUE(lane.Add(State(1, 0.1)));
  EXPECT_TRUE(lane.Add(State(2, 0.2)));
  // A lockstep joint's resend of state 2, then an older one: both repeats.
  EXPECT_FALSE(lane.Add(State(2, 0.25)));
  EXPECT_FALSE(lane.Add(State(1, 0.3)));
  EXPECT_TRUE(lane.Add(State(4, 0.4)));  // a gap is kept: the hole shows in the count
  ASSERT_EQ(lane.states().size(), 3u);
  EXPECT_EQ(lane.states()[1].measured_position_rad(), 0.2);  // the first of the repeats is kept
  EXPECT_EQ(lane.states()[2].sequence(), 4u);

  EXPECT_TRUE(lane.Add(Command(1)));
  EXPECT_FALSE(lane.Add(Command(1)));  // the controller repeating its answer
  EXPECT_TRUE(lane.Add(Command(2)));
  EXPECT_TRUE(lane.Add(Diagnostics(1)));
  EXPECT_FALSE(lane.Add(Diagnostics(0)));
  EXPECT_EQ(lane.commands().size(), 2u);
  EXPECT_EQ(lane.diagnostics().size(), 1u);
  EXPECT_EQ(lane.rows(), 6u);
}

TEST(LaneRecording, FirstSampleOfEachKindIsKeptWhateverItsSequence) {
  LaneRecording lane;
  EXPECT_TRUE(lane.Add(State(0)));
  EXPECT_TRUE(lane.Add(Command(0)));
  EXPECT_TRUE(lane.Add(Diagnostics(0)));
  EXPECT_EQ(lane.rows(), 3u);
}

TEST(LaneRecording, CompleteWithEveryStateAndTheAnswersBeforeTheFinalOne) {
  // 5 states: the final one has no answer, so 4 of each answer.
  EXPECT_TRUE(Lane(5, 4).HasAllStates(5));
  EXPECT_TRUE(Lane(5, 4).HasAllAnswers(5));
  EXPECT_FALSE(Lane(4, 4).HasAllStates(5));
  EXPECT_FALSE(Lane(5, 3).HasAllAnswers(5));
  LaneRecording no_diagnostics = Lane(5, 0);
  for (std::uint64_t k = 1; k <= 4; ++k) no_diagnostics.Add(Command(k));
  EXPECT_FALSE(no_diagnostics.HasAllAnswers(5));
  // Nothing expected: never complete.
  EXPECT_TRUE(Lane(0, 0).HasAllStates(0));
  EXPECT_FALSE(Lane(3, 3).HasAllAnswers(0));
}

TEST(RecordingCompletion, CompleteAtOnceWhenEveryLaneHasItsStatesAndAnswers) {
  RecordingCompletion completion(5);
  const Clock::time_point t0{};
  EXPECT_FALSE(completion.Check({Lane(5, 4), Lane(4, 4)}, t0));
  EXPECT_TRUE(completion.Check({Lane(5, 4), Lane(5, 4)}, t0 + milliseconds(1)));
}

TEST(RecordingCompletion, MissingAnswersGetAGracePeriodAfterTheLastState) {
  // A real-time controller skipped states: every state is in, answers are not.
  RecordingCompletion completion(5, milliseconds(500));
  const Clock::time_point t0{};
  const std::vector<LaneRecording> lanes = {Lane(5, 4), Lane(5, 2)};
  EXPECT_FALSE(completion.Check(lanes, t0));
  EXPECT_FALSE(completion.Check(lanes, t0 + milliseconds(500)));
  EXPECT_TRUE(completion.Check(lanes, t0 + milliseconds(501)));
}

TEST(RecordingCompletion, GraceStartsOnlyWhenEveryStateIsIn) {
  RecordingCompletion completion(5, milliseconds(500));
  const Clock::time_point t0{};
  // Long without all states: no grace counted.
  EXPECT_FALSE(completion.Check({Lane(4, 2)}, t0));
  EXPECT_FALSE(completion.Check({Lane(4, 2)}, t0 + milliseconds(2000)));
  // The grace runs from the first check that saw every state.
  EXPECT_FALSE(completion.Check({Lane(5, 2)}, t0 + milliseconds(3000)));
  EXPECT_FALSE(completion.Check({Lane(5, 2)}, t0 + milliseconds(3400)));
  EXPECT_TRUE(completion.Check({Lane(5, 2)}, t0 + milliseconds(3501)));
}

TEST(RecordingCompletion, NothingExpectedIsNeverComplete) {
  RecordingCompletion completion(0);
  const Clock::time_point t0{};
  EXPECT_FALSE(completion.Check({Lane(10, 9)}, t0));
  EXPECT_FALSE(completion.Check({Lane(10, 9)}, t0 + std::chrono::hours(1)));
}

}  // namespace
}  // namespace stiction::recorder
