#include "stiction/recorder/recorder_node.h"

#include <stiction/wire/stictionPubSubTypes.h>

#include <cerrno>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "stiction/dds/participant.h"
#include "stiction/dds/reader.h"
#include "stiction/dds/waiter.h"
#include "stiction/dds/wire_csv.h"

namespace stiction::recorder {

namespace {

using wire::CompensatorDiagnostics;
using wire::JointState;
using wire::TorqueCommand;

struct LaneReaders {
  LaneReaders(dds::Participant& participant, const dds::LaneTopics& topics,
              const std::string& profile)
      : state(participant, topics.joint_state, {profile, dds::ReceiveMode::kPoll, {}}),
        command(participant, topics.torque_command, {profile, dds::ReceiveMode::kPoll, {}}),
        diagnostics(participant, topics.diagnostics, {profile, dds::ReceiveMode::kPoll, {}}) {}
  dds::Reader<wire::JointStatePubSubType> state;
  dds::Reader<wire::TorqueCommandPubSubType> command;
  dds::Reader<wire::CompensatorDiagnosticsPubSubType> diagnostics;
  std::vector<JointState> states;
  std::vector<TorqueCommand> commands;
  std::vector<CompensatorDiagnostics> diagnostics_rows;
};

void WriteLane(const RecorderOptions& o, const std::string& lane, const LaneReaders& r) {
  dds::WriteJointStateCsv(dds::JointStateCsv(o.out_dir, lane), r.states);
  dds::WriteTorqueCommandCsv(dds::TorqueCommandCsv(o.out_dir, lane), r.commands, o.servo_period_s);
  dds::WriteDiagnosticsCsv(dds::DiagnosticsCsv(o.out_dir, lane), r.diagnostics_rows,
                           o.servo_period_s);
}

}  // namespace

RecorderSummary RunRecorderNode(const RecorderOptions& options, dds::ShutdownSignal& shutdown,
                                std::shared_ptr<spdlog::logger> log) {
  if (options.lanes.empty()) throw dds::DdsError("recorder: no lanes to record");
  dds::Participant participant({options.domain_id, options.qos.participant_profile, ""}, log);
  std::vector<std::unique_ptr<LaneReaders>> lanes;
  dds::Waiter waiter;
  for (const std::string& lane : options.lanes) {
    lanes.push_back(std::make_unique<LaneReaders>(
        participant, dds::LaneTopicsFor(lane, options.topic_suffix), options.qos.reader_profile));
    lanes.back()->states.reserve(options.expected_states);
    lanes.back()->commands.reserve(options.expected_states);
    lanes.back()->diagnostics_rows.reserve(options.expected_states);
    waiter.AttachReader(lanes.back()->state);
    waiter.AttachReader(lanes.back()->command);
    waiter.AttachReader(lanes.back()->diagnostics);
  }
  log->info("recorder up on domain {}: {} lane(s), {} states each expected", options.domain_id,
            lanes.size(), options.expected_states);

  RecorderSummary summary;
  const auto start = std::chrono::steady_clock::now();
  JointState state;
  TorqueCommand command;
  CompensatorDiagnostics diagnostics;
  std::uint64_t received = 0;
  auto last_sample = std::chrono::steady_clock::now();
  bool states_complete = false;
  auto states_complete_at = last_sample;
  while (true) {
    waiter.Wait(std::chrono::milliseconds(50));
    bool all_done = options.expected_states > 0;
    bool all_states = all_done;
    const std::uint64_t before = received;
    for (auto& lane : lanes) {
      const std::size_t had =
          lane->states.size() + lane->commands.size() + lane->diagnostics_rows.size();
      // A lockstep joint resends a state that got no answer within 100 ms,
      // and the controller repeats its answer: reliable delivery from one
      // writer is in order, so a sequence not above the last one recorded is
      // such a repeat. Counting it would make a recording with holes look
      // complete.
      while (lane->state.TakeNext(state)) {
        if (lane->states.empty() || state.sequence() > lane->states.back().sequence()) {
          lane->states.push_back(state);
        }
      }
      while (lane->command.TakeNext(command)) {
        if (lane->commands.empty() ||
            command.answers_sequence() > lane->commands.back().answers_sequence()) {
          lane->commands.push_back(command);
        }
      }
      while (lane->diagnostics.TakeNext(diagnostics)) {
        if (lane->diagnostics_rows.empty() ||
            diagnostics.answers_sequence() > lane->diagnostics_rows.back().answers_sequence()) {
          lane->diagnostics_rows.push_back(diagnostics);
        }
      }
      // A lane is complete with its final state and the N − 1 answers before
      // it; they come from different writers, so their order is not fixed.
      const std::uint64_t answers = options.expected_states > 0 ? options.expected_states - 1 : 0;
      if (lane->states.size() < options.expected_states) all_states = false;
      if (lane->commands.size() < answers || lane->diagnostics_rows.size() < answers) {
        all_done = false;
      }
      received += lane->states.size() + lane->commands.size() + lane->diagnostics_rows.size() - had;
    }
    const auto now = std::chrono::steady_clock::now();
    if (received != before) last_sample = now;
    // Every final state is in. Real-time controllers skip states, so not
    // every state has an answer: give the last answers half a second.
    if (all_states && !all_done) {
      if (!states_complete) states_complete_at = now;
      states_complete = true;
      if (now - states_complete_at > std::chrono::milliseconds(500)) all_done = true;
    }
    all_done = all_done && all_states;
    if (all_done) {
      summary.complete = true;
      summary.stop_reason = "all lanes complete";
      break;
    }
    if (shutdown.requested()) {
      summary.stop_reason = "shutdown requested";
      break;
    }
    // The loops ended without everything reaching us (a recorder that fell
    // behind a keep-last-1 writer loses samples): write what we have.
    if (received > 0 && options.idle_stop_s > 0.0 &&
        std::chrono::duration<double>(now - last_sample).count() > options.idle_stop_s) {
      summary.stop_reason = "no sample for " + std::to_string(options.idle_stop_s) + " s";
      break;
    }
    if (options.timeout_s > 0.0 &&
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() >
            options.timeout_s) {
      summary.stop_reason = "timeout";
      break;
    }
  }
  for (std::size_t i = 0; i < lanes.size(); ++i) {
    WriteLane(options, options.lanes[i], *lanes[i]);
    summary.lanes.push_back({options.lanes[i], lanes[i]->states.size(), lanes[i]->commands.size(),
                             lanes[i]->diagnostics_rows.size(),
                             lanes[i]->state.counters().samples_lost.load() +
                                 lanes[i]->command.counters().samples_lost.load() +
                                 lanes[i]->diagnostics.counters().samples_lost.load()});
    const LaneRecordCount& c = summary.lanes.back();
    log->info(
        "recorder: lane {}: {} states, {} commands, {} diagnostics, {} lost{}", c.lane, c.states,
        c.commands, c.diagnostics, c.samples_lost,
        options.expected_states > 0 && c.states < options.expected_states ? " (INCOMPLETE)" : "");
  }
  return summary;
}

}  // namespace stiction::recorder
