#include "stiction/recorder/lane_recording.h"

namespace stiction::recorder {

void LaneRecording::Reserve(std::uint64_t samples) {
  states_.reserve(samples);
  commands_.reserve(samples);
  diagnostics_.reserve(samples);
}

bool LaneRecording::Add(const wire::JointState& state) {
  if (!states_.empty() && state.sequence() <= states_.back().sequence()) return false;
  states_.push_back(state);
  return true;
}

bool LaneRecording::Add(const wire::TorqueCommand& command) {
  if (!commands_.empty() && command.answers_sequence() <= commands_.back().answers_sequence()) {
    return false;
  }
  commands_.push_back(command);
  return true;
}

bool LaneRecording::Add(const wire::CompensatorDiagnostics& diagnostics) {
  if (!diagnostics_.empty() &&
      diagnostics.answers_sequence() <= diagnostics_.back().answers_sequence()) {
    return false;
  }
  diagnostics_.push_back(diagnostics);
  return true;
}

bool LaneRecording::HasAllStates(std::uint64_t expected_states) const {
  return states_.size() >= expected_states;
}

bool LaneRecording::HasAllAnswers(std::uint64_t expected_states) const {
  // The final state and the N − 1 answers before it come from different
  // writers, so their order is not fixed.
  if (expected_states == 0) return false;
  const std::uint64_t answers = expected_states - 1;
  return commands_.size() >= answers && diagnostics_.size() >= answers;
}

bool RecordingCompletion::Check(const std::vector<LaneRecording>& lanes,
                                std::chrono::steady_clock::time_point now) {
  if (expected_states_ == 0) return false;
  bool all_states = true;
  bool all_answers = true;
  for (const LaneRecording& lane : lanes) {
    all_states = all_states && lane.HasAllStates(expected_states_);
    all_answers = all_answers && lane.HasAllAnswers(expected_states_);
  }
  if (!all_states) return false;
  if (all_answers) return true;
  if (!states_complete_) {
    states_complete_ = true;
    states_complete_at_ = now;
  }
  return now - states_complete_at_ > answer_grace_;
}

}  // namespace stiction::recorder
