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
#include "stiction/recorder/lane_recording.h"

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
};

void WriteLane(const RecorderOptions& o, const std::string& lane, const LaneRecording& r) {
  dds::WriteJointStateCsv(dds::JointStateCsv(o.out_dir, lane), r.states());
  dds::WriteTorqueCommandCsv(dds::TorqueCommandCsv(o.out_dir, lane), r.commands(),
                             o.servo_period_s);
  dds::WriteDiagnosticsCsv(dds::DiagnosticsCsv(o.out_dir, lane), r.diagnostics(), o.servo_period_s);
}

}  // namespace

RecorderSummary RunRecorderNode(const RecorderOptions& options, dds::ShutdownSignal& shutdown,
                                std::shared_ptr<spdlog::logger> log) {
  if (options.lanes.empty()) throw dds::DdsError("recorder: no lanes to record");
  dds::Participant participant({options.domain_id, options.qos.participant_profile, ""}, log);
  std::vector<std::unique_ptr<LaneReaders>> lanes;
  std::vector<LaneRecording> recordings;
  dds::Waiter waiter;
  for (const std::string& lane : options.lanes) {
    lanes.push_back(std::make_unique<LaneReaders>(
        participant, dds::LaneTopicsFor(lane, options.topic_suffix), options.qos.reader_profile));
    recordings.emplace_back().Reserve(options.expected_states);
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
  RecordingCompletion completion(options.expected_states);
  while (true) {
    waiter.Wait(std::chrono::milliseconds(50));
    const std::uint64_t before = received;
    for (std::size_t i = 0; i < lanes.size(); ++i) {
      LaneReaders& readers = *lanes[i];
      LaneRecording& recording = recordings[i];
      const std::uint64_t had = recording.rows();
      while (readers.state.TakeNext(state)) recording.Add(state);
      while (readers.command.TakeNext(command)) recording.Add(command);
      while (readers.diagnostics.TakeNext(diagnostics)) recording.Add(diagnostics);
      received += recording.rows() - had;
    }
    const auto now = std::chrono::steady_clock::now();
    if (received != before) last_sample = now;
    if (completion.Check(recordings, now)) {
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
    const LaneRecording& recording = recordings[i];
    WriteLane(options, options.lanes[i], recording);
    summary.lanes.push_back({options.lanes[i], recording.states().size(),
                             recording.commands().size(), recording.diagnostics().size(),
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
