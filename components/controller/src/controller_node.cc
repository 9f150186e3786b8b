#include "stiction/controller/controller_node.h"

#include <stiction/wire/stictionPubSubTypes.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <mutex>
#include <thread>

#include "stiction/controller/lane_controller.h"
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
  const double ts = options.scenario.servo_period_s;
  const std::uint64_t cycles = options.scenario.Cycles();
  LaneController lane(core::MakeCompensator(options.compensator), options.scenario.trajectory, ts,
                      cycles, options.scenario.joint.torque_limit_nm, options.recovery);
  const std::uint32_t lane_id = dds::LaneId(options.lane);
  const dds::LaneTopics topics = dds::LaneTopicsFor(options.lane, options.topic_suffix);
  const std::string compensator_type = lane.compensator().type();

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
  std::atomic<bool> completed{false};
  std::atomic<std::int64_t> last_state_ns{dds::SteadyClockNs()};
  std::atomic<bool> seen_state{false};  // a joint state of this lane arrived
  std::atomic<std::uint64_t> last_answered{0};
  // --inject-stall-ms: the answering thread sleeps once, at the first state at
  // or after inject_stall.at_s (a stalled machine, reproducible in one run).
  bool stall_pending = options.inject_stall.active();
  // The state is answered on the Fast DDS delivery thread, the moment it
  // arrives (no hand-off to another thread: one wake-up less per cycle). The
  // mutex only orders the callback against the final read of the summary.
  std::mutex answering;

  const auto handle = [&](const JointState& s, std::uint64_t source_id) {
    if (s.lane_id() != lane_id) {
      ++summary.ignored_states;
      return;
    }
    if (stall_pending && static_cast<double>(s.sequence()) * ts >= options.inject_stall.at_s) {
      stall_pending = false;
      log->warn("lane {}: injected stall of {:.0f} ms at state {}", options.lane,
                options.inject_stall.duration_s * 1e3, s.sequence());
      std::this_thread::sleep_for(std::chrono::duration<double>(options.inject_stall.duration_s));
    }
    LaneStateSample sample;
    sample.sequence = s.sequence();
    sample.measured_position_rad = s.measured_position_rad();
    sample.safe_state = (s.fault_flags() & wire::kFaultSafeState) != 0;
    sample.torque_saturated = (s.fault_flags() & wire::kFaultTorqueSaturated) != 0;
    sample.command_rejected = (s.fault_flags() & wire::kFaultCommandRejectedLastCycle) != 0;
    sample.command_missing = (s.fault_flags() & wire::kFaultCommandMissing) != 0;
    sample.command_late = (s.fault_flags() & wire::kFaultCommandLate) != 0;
    sample.source_id = source_id;
    const std::uint64_t restarts_before = lane.counters().restarts;
    const std::int64_t start = dds::SteadyClockNs();
    const LaneAnswer answer = lane.Update(sample);
    const std::int64_t stop = dds::SteadyClockNs();
    if (lane.counters().restarts != restarts_before) {
      log->warn("lane {}: a new joint run (state {} from another writer): compensator reset",
                options.lane, s.sequence());
    }
    switch (answer.action) {
      case LaneAction::kIgnore:
        return;
      case LaneAction::kFinished:
        summary.completed = true;
        return;
      case LaneAction::kRepeat:
        // The joint resent a state it got no answer for: repeat the answer
        // (recomputing would advance the compensator's state a second time).
        command_writer.Write(command);
        diagnostics_writer.Write(diagnostics);
        return;
      case LaneAction::kAnswer:
        break;
    }
    const std::uint64_t k = answer.answers_sequence;
    command.answers_sequence(k);
    command.lane_id(lane_id);
    command.torque_nm(answer.torque_nm);
    command.source_stamp_ns(stop);
    command_writer.Write(command);

    diagnostics.answers_sequence(k);
    diagnostics.lane_id(lane_id);
    diagnostics.friction_estimate_nm(answer.output.friction_estimate_nm);
    diagnostics.filtered_error_rad_s(answer.output.filtered_error_rad_s);
    diagnostics.weight_norm(answer.output.weight_norm);
    diagnostics.desired_position_rad(answer.desired.position_rad);
    diagnostics.desired_velocity_rad_s(answer.desired.velocity_rad_s);
    diagnostics.compute_time_ns(static_cast<double>(stop - start));
    diagnostics.rejected_inputs(lane.compensator().rejected_inputs());
    diagnostics_writer.Write(diagnostics);
    if (recording && recorded_commands.size() < recorded_commands.capacity()) {
      recorded_commands.push_back(command);
      recorded_diagnostics.push_back(diagnostics);
    }
    last_answered.store(k);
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
  reader_options.on_sample = [&](const void* sample, std::uint64_t source_id) {
    std::lock_guard<std::mutex> lock(answering);
    if (completed.load()) return;
    handle(*static_cast<const JointState*>(sample), source_id);
    last_state_ns.store(dds::SteadyClockNs());
    seen_state.store(true);
    if (summary.completed) completed.store(true);
  };
  dds::Reader<wire::JointStatePubSubType> state_reader(participant, topics.joint_state,
                                                       reader_options);

  log->info("lane {}: {} controller up on domain {}, waiting for the joint", options.lane,
            compensator_type, options.domain_id);
  if (!state_reader.WaitForWriters(1, startup_timeout)) {
    throw dds::DdsError("lane " + options.lane + ": no joint matched within " +
                        std::to_string(options.startup_timeout_s) + " s");
  }

  // The main thread only watches: shutdown, the end of the run, a lost joint.
  // The joint is lost when its state writer loses liveliness (lease of the
  // QoS profile, 50 ms in control_loop.xml) or no state came for
  // joint_silence_s. The controller then idles — nothing to answer, the main
  // thread sleeps in bounded waits — and answers again when a joint is back,
  // or exits after idle_exit_s. A restarted joint is recognised by
  // LaneController from its new writer, whatever this thread has noticed.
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
      continue;
    }
    if (!lost && (liveliness_lost || quiet_s > options.joint_silence_s)) {
      lost = true;
      ++summary.joint_losses;
      const std::uint64_t last_seen = last_answered.load();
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
  const LaneControllerCounters& lc = lane.counters();
  summary.answered_states = lc.answered;
  summary.skipped_states = lc.skipped;
  summary.ignored_states += lc.ignored;
  summary.repeated_answers = lc.repeated;
  summary.joint_restarts = lc.restarts;
  summary.clamped_commands = lc.clamped;
  summary.not_applied_states = lc.not_applied;
  summary.held_states = lc.held;
  summary.safe_state_reentries = lc.reentries;
  summary.rejected_inputs = lane.compensator().rejected_inputs();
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
      "{}, rejected inputs {}, joint lost {} time(s), restarted {} time(s), limited to the "
      "torque limit {}, not applied {}, held {} (safe-state entries seen {})",
      options.lane, summary.stop_reason, summary.answered_states, summary.repeated_answers,
      summary.skipped_states, summary.ignored_states, summary.rejected_inputs, summary.joint_losses,
      summary.joint_restarts, summary.clamped_commands, summary.not_applied_states,
      summary.held_states, summary.safe_state_reentries);
  return summary;
}

}  // namespace stiction::controller
