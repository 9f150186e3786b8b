#pragma once

// What the recorder keeps of one lane, and when a recording is complete,
// without DDS: the node takes samples from its readers and hands them here;
// the unit tests hand plain samples.

#include <stiction/wire/stiction.h>

#include <chrono>
#include <cstdint>
#include <vector>

namespace stiction::recorder {

/// One lane's joint states, torque commands and diagnostics, in the order of
/// their sequence numbers.
///
/// A lockstep joint resends a state that got no answer within 100 ms, and the
/// controller repeats its answer: reliable delivery from one writer is in
/// order, so a sample whose sequence (a state's sequence, an answer's
/// answers_sequence) is not above the last one kept is such a repeat and is
/// dropped. Counting it would make a recording with holes look complete.
class LaneRecording {
 public:
  /// Room for `samples` of each kind (no reallocation while recording).
  void Reserve(std::uint64_t samples);

  /// Keeps the sample unless it repeats (see above); true if kept.
  bool Add(const wire::JointState& state);
  bool Add(const wire::TorqueCommand& command);
  bool Add(const wire::CompensatorDiagnostics& diagnostics);

  /// A lane of `expected_states` states (cycles + 1: the joint also publishes
  /// its final state) has them all.
  bool HasAllStates(std::uint64_t expected_states) const;
  /// ... and the expected_states − 1 commands and diagnostics answering
  /// every state before the final one (false when expected_states is 0).
  bool HasAllAnswers(std::uint64_t expected_states) const;

  /// Samples kept, of all three kinds.
  std::uint64_t rows() const { return states_.size() + commands_.size() + diagnostics_.size(); }

  const std::vector<wire::JointState>& states() const { return states_; }
  const std::vector<wire::TorqueCommand>& commands() const { return commands_; }
  const std::vector<wire::CompensatorDiagnostics>& diagnostics() const { return diagnostics_; }

 private:
  std::vector<wire::JointState> states_;
  std::vector<wire::TorqueCommand> commands_;
  std::vector<wire::CompensatorDiagnostics> diagnostics_;
};

/// Whether a recording of `expected_states` states per lane is complete:
/// every lane has all its states, and all its answers — or, since real-time
/// controllers skip states and so leave some unanswered, `answer_grace` has
/// passed since every final state was in. With expected_states 0 a
/// recording is never complete (it runs until shutdown, idle or timeout).
class RecordingCompletion {
 public:
  static constexpr std::chrono::milliseconds kAnswerGrace{500};

  explicit RecordingCompletion(std::uint64_t expected_states,
                               std::chrono::steady_clock::duration answer_grace = kAnswerGrace)
      : expected_states_(expected_states), answer_grace_(answer_grace) {}

  /// Looks at `lanes` at time `now`; true once the recording is complete.
  bool Check(const std::vector<LaneRecording>& lanes, std::chrono::steady_clock::time_point now);

 private:
  std::uint64_t expected_states_{0};
  std::chrono::steady_clock::duration answer_grace_{kAnswerGrace};
  bool states_complete_{false};
  std::chrono::steady_clock::time_point states_complete_at_{};
};

}  // namespace stiction::recorder
