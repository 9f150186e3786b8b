#include "stiction/controller/controller_node.h"

#include <stiction/wire/stictionPubSubTypes.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <mutex>

#include "stiction/dds/clock.h"
#include "stiction/dds/participant.h"
#include "stiction/dds/reader.h"
#include "stiction/dds/wire_csv.h"
#include "stiction/dds/writer.h"

namespace stiction::controller {

ControllerRunSummary RunControllerNode(const ControllerNodeOptions& options,
                                       dds::ShutdownSignal& shutdown,
                                       std::shared_ptr<spdlog::logger> log) {
  using wire::CompensatorDiagnostics;
  using wire::JointState;
  using wire::TorqueCommand;

  options.scenario.Validate();
  const core::Trajectory trajectory(options.scenario.trajectory);
  std::unique_ptr<core::Compensator> compensator = core::MakeCompensator(options.compensator);
  const double ts = options.scenario.servo_period_s;
  const std::uint64_t cycles = options.scenario.Cycles();
  const std::uint32_t lane_id = dds::LaneId(options.lane);
  const dds::LaneTopics topics = dds::LaneTopicsFor(options.lane, options.topic_suffix);

  dds::Participant participant(
      {options.domain_id, options.qos.participant_profile, "", options.drop_data_percent}, log);
  dds::Writer<wire::TorqueCommandPubSubType> command_writer(participant, topics.torque_command,
                                                            {options.qos.writer_profile, {}});
  dds::Writer<wire::CompensatorDiagnosticsPubSubType> diagnostics_writer(
      participant, topics.diagnostics, {options.qos.writer_profile, {}});

  ControllerRunSummary summary;
  TorqueCommand command;
  CompensatorDiagnostics diagnostics;
  const bool recording = !options.record_dir.empty();
  std::vector<TorqueCommand> recorded_commands;
  std::vector<CompensatorDiagnostics> recorded_diagnostics;
  if (recording) {
    recorded_commands.reserve(cycles);
    recorded_diagnostics.reserve(cycles);
  }
  bool have_previous = false;
  std::uint64_t previous = 0;
  std::atomic<bool> completed{false};
  std::atomic<std::int64_t> last_state_ns{dds::SteadyClockNs()};
  // Set by the main thread when the joint is lost; a state with an older
  // sequence number after that is a restarted joint (see below).
  std::atomic<bool> joint_lost{false};
  std::atomic<bool> seen_state{false};  // a joint state of this lane arrived
  // The state is answered on the Fast DDS delivery thread, the moment it
  // arrives (no hand-off to another thread: one wake-up less per cycle). The
  // mutex only orders the callback against the final read of the summary.
  std::mutex answering;

  const auto handle = [&](const JointState& s) {
    if (have_previous && s.lane_id() == lane_id && s.sequence() == previous &&
        summary.answered_states > 0) {
      // The joint resent a state it got no answer for: repeat the answer
      // (recomputing would advance the compensator's state a second time).
      command_writer.Write(command);
      diagnostics_writer.Write(diagnostics);
      ++summary.repeated_answers;
      return;
    }
    if (s.lane_id() == lane_id && have_previous && s.sequence() < previous && joint_lost.load()) {
      // The joint was lost and one is back from an earlier cycle: a new run.
      // Start over as for the first state (ė must not difference across it).
      compensator->Reset();
      have_previous = false;
      ++summary.joint_restarts;
      joint_lost.store(false);
    }
    if (s.lane_id() != lane_id || (have_previous && s.sequence() <= previous)) {
      ++summary.ignored_states;
      return;
    }
    const std::uint64_t k = s.sequence();
    if (k >= cycles) {
      summary.completed = true;
      return;
    }
    // Time between the states we answer: one period, or more if states were
    // missed (real time) — ė must be a difference over the real interval.
    const std::uint64_t gap = have_previous ? k - previous : 1;
    if (gap > 1) summary.skipped_states += gap - 1;
    previous = k;
    have_previous = true;

    core::ControlInput input;
    input.desired = trajectory.At(static_cast<double>(k) * ts);
    input.measured_position_rad = s.measured_position_rad();
    const std::int64_t start = dds::SteadyClockNs();
    const core::ControlOutput out = compensator->Update(input, static_cast<double>(gap) * ts);
    const std::int64_t stop = dds::SteadyClockNs();

    command.answers_sequence(k);
    command.lane_id(lane_id);
    command.torque_nm(out.torque_nm);
    command.source_stamp_ns(stop);
    command_writer.Write(command);

    diagnostics.answers_sequence(k);
    diagnostics.lane_id(lane_id);
    diagnostics.friction_estimate_nm(out.friction_estimate_nm);
    diagnostics.filtered_error_rad_s(out.filtered_error_rad_s);
    diagnostics.weight_norm(out.weight_norm);
    diagnostics.desired_position_rad(input.desired.position_rad);
    diagnostics.desired_velocity_rad_s(input.desired.velocity_rad_s);
    diagnostics.compute_time_ns(static_cast<double>(stop - start));
    diagnostics.rejected_inputs(compensator->rejected_inputs());
    diagnostics_writer.Write(diagnostics);
    if (recording && recorded_commands.size() < recorded_commands.capacity()) {
      recorded_commands.push_back(command);
      recorded_diagnostics.push_back(diagnostics);
    }
    ++summary.answered_states;
  };

  // The state reader is created only when every reader that must see the
  // answers is matched: the joint waits for it before publishing state 0.
  const std::chrono::milliseconds startup_timeout(
      static_cast<std::int64_t>(options.startup_timeout_s * 1e3));
  if (!command_writer.WaitForReaders(options.command_readers, startup_timeout) ||
      !diagnostics_writer.WaitForReaders(options.diagnostics_readers, startup_timeout)) {
    throw dds::DdsError("lane " + options.lane + ": " + std::to_string(options.command_readers) +
                        " command and " + std::to_string(options.diagnostics_readers) +
                        " diagnostics readers did not match within " +
                        std::to_string(options.startup_timeout_s) + " s");
  }
  dds::ReaderOptions reader_options;
  reader_options.profile = options.qos.reader_profile;
  reader_options.mode = dds::ReceiveMode::kCallback;
  reader_options.on_sample = [&](const void* sample) {
    std::lock_guard<std::mutex> lock(answering);
    if (completed.load()) return;
    handle(*static_cast<const JointState*>(sample));
    last_state_ns.store(dds::SteadyClockNs());
    seen_state.store(true);
    if (summary.completed) completed.store(true);
  };
  dds::Reader<wire::JointStatePubSubType> state_reader(participant, topics.joint_state,
                                                       reader_options);

  log->info("lane {}: {} controller up on domain {}, waiting for the joint", options.lane,
            compensator->type(), options.domain_id);
  if (!state_reader.WaitForWriters(1, startup_timeout)) {
    throw dds::DdsError("lane " + options.lane + ": no joint matched within " +
                        std::to_string(options.startup_timeout_s) + " s");
  }

  // The main thread only watches: shutdown, the end of the run, a lost joint.
  // The joint is lost when its state writer loses liveliness (lease of the
  // QoS profile, 50 ms in control_loop.xml) or no state came for
  // joint_silence_s. The controller then idles — nothing to answer, the main
  // thread sleeps in bounded waits — and answers again when a joint is back
  // (a restarted joint from its first state on), or exits after idle_exit_s.
  bool lost = false;
  while (!shutdown.requested() && !completed.load()) {
    shutdown.WaitFor(std::chrono::milliseconds(50), std::chrono::milliseconds(10));
    const double quiet_s = static_cast<double>(dds::SteadyClockNs() - last_state_ns.load()) * 1e-9;
    if (!seen_state.load()) {
      // Matched, but the joint has not started: it waits for its other state
      // readers (a recorder can take many seconds to come up). Not a lost
      // joint; the bound is the start-up one.
      if (quiet_s > std::max(options.idle_exit_s, options.startup_timeout_s)) {
        summary.stop_reason = "joint never started";
        break;
      }
      continue;
    }
    const dds::EndpointCounters& c = state_reader.counters();
    const bool liveliness_lost = c.not_alive_writers.load() > 0 && c.alive_writers.load() == 0;
    if (quiet_s < 0.1 && !liveliness_lost) {
      if (lost) log->warn("lane {}: joint is back", options.lane);
      lost = false;
      joint_lost.store(false);  // (a restarted joint was seen by its first state)
      continue;
    }
    if (!lost && (liveliness_lost || quiet_s > options.joint_silence_s)) {
      lost = true;
      joint_lost.store(true);
      ++summary.joint_losses;
      std::uint64_t last_seen = 0;
      {
        std::lock_guard<std::mutex> lock(answering);
        last_seen = previous;
      }
      log->warn("lane {}: joint lost ({}; no state for {:.3f} s, last {}); idling", options.lane,
                liveliness_lost ? "liveliness lost" : "silent", quiet_s, last_seen);
    }
    if (options.idle_exit_s > 0.0 && quiet_s > options.idle_exit_s) {
      summary.stop_reason = "joint silent";
      break;
    }
  }
  completed.store(true);  // no more answers from here on
  std::lock_guard<std::mutex> lock(answering);
  if (summary.stop_reason.empty()) {
    summary.stop_reason = summary.completed ? "joint finished" : "shutdown requested";
  }
  summary.rejected_inputs = compensator->rejected_inputs();
  const dds::InjectedLoss loss = participant.injected_loss();
  summary.transport_data_messages = loss.data_messages;
  summary.transport_dropped_messages = loss.dropped_messages;
  if (options.drop_data_percent > 0) {
    log->warn("lane {}: fault injection dropped {} of {} outgoing DATA messages", options.lane,
              loss.dropped_messages, loss.data_messages);
  }
  if (recording) {
    dds::WriteTorqueCommandCsv(dds::TorqueCommandCsv(options.record_dir, options.lane),
                               recorded_commands, ts);
    dds::WriteDiagnosticsCsv(dds::DiagnosticsCsv(options.record_dir, options.lane),
                             recorded_diagnostics, ts);
  }
  command_writer.entity().wait_for_acknowledgments(eprosima::fastrtps::Duration_t(2, 0));
  diagnostics_writer.entity().wait_for_acknowledgments(eprosima::fastrtps::Duration_t(2, 0));
  log->info(
      "lane {}: controller stopped ({}): answered {}, repeated {}, skipped {}, ignored "
      "{}, rejected inputs {}, joint lost {} time(s), restarted {} time(s)",
      options.lane, summary.stop_reason, summary.answered_states, summary.repeated_answers,
      summary.skipped_states, summary.ignored_states, summary.rejected_inputs, summary.joint_losses,
      summary.joint_restarts);
  return summary;
}

}  // namespace stiction::controller
