#include "stiction/controller/controller_node.h"

#include <stiction/wire/stictionPubSubTypes.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <mutex>
#include <thread>
#include <type_traits>

#include "stiction/controller/lane_controller.h"
#include "stiction/core/errors.h"
#include "stiction/dds/clock.h"
#include "stiction/dds/loop_timing.h"
#include "stiction/dds/participant.h"
#include "stiction/dds/reader.h"
#include "stiction/dds/wire_csv.h"
#include "stiction/dds/writer.h"

namespace stiction::controller {

namespace {

using wire::CompensatorDiagnostics;
using wire::JointState;
using wire::TorqueCommand;

static_assert(std::tuple_size_v<std::decay_t<decltype(TorqueCommand().planned_torque_nm())>> ==
                  core::kCommandHorizon,
              "the wire's planned-torque horizon is core::kCommandHorizon long");

// The lane of the scenario; a lane the scenario does not have (`control
// --lane X --compensator-config F`) runs on the scenario's joint and trajectory.
const core::LaneSpec* FindLane(const core::ScenarioParams& scenario, const std::string& lane) {
  for (const core::LaneSpec& spec : scenario.lanes) {
    if (spec.name == lane) return &spec;
  }
  return nullptr;
}
const core::JointParams& JointOfLane(const core::ScenarioParams& scenario,
                                     const std::string& lane) {
  const core::LaneSpec* spec = FindLane(scenario, lane);
  return spec != nullptr ? spec->joint : scenario.joint;
}
const core::TrajectoryParams& TrajectoryOfLane(const core::ScenarioParams& scenario,
                                               const std::string& lane) {
  const core::LaneSpec* spec = FindLane(scenario, lane);
  return spec != nullptr ? spec->trajectory : scenario.trajectory;
}

LaneStateSample ToSample(const JointState& s, std::uint64_t source_id) {
  LaneStateSample sample;
  sample.sequence = s.sequence();
  sample.measured_position_rad = s.measured_position_rad();
  sample.safe_state = (s.fault_flags() & wire::kFaultSafeState) != 0;
  sample.torque_saturated = (s.fault_flags() & wire::kFaultTorqueSaturated) != 0;
  sample.command_rejected = (s.fault_flags() & wire::kFaultCommandRejectedLastCycle) != 0;
  sample.command_missing = (s.fault_flags() & wire::kFaultCommandMissing) != 0;
  sample.command_late = (s.fault_flags() & wire::kFaultCommandLate) != 0;
  sample.source_id = source_id;
  return sample;
}

// The once-per-process injected stall (--inject-stall-ms): the first state of
// any lane at or after inject_stall.at_s stalls the thread answering it.
class StallOnce {
 public:
  explicit StallOnce(const dds::StallInjection& stall) : stall_(stall), pending_(stall.active()) {}
  void MaybeStall(double sim_time_s, const std::string& lane, std::uint64_t sequence,
                  spdlog::logger& log) {
    if (!pending_.load(std::memory_order_relaxed) || sim_time_s < stall_.at_s) return;
    if (!pending_.exchange(false)) return;
    log.warn("lane {}: injected stall of {:.0f} ms at state {}", lane, stall_.duration_s * 1e3,
             sequence);
    std::this_thread::sleep_for(std::chrono::duration<double>(stall_.duration_s));
  }

 private:
  dds::StallInjection stall_;
  std::atomic<bool> pending_;
};

// One lane of the process: its LaneController, its endpoints, its records.
// The state is answered on the Fast DDS delivery thread, the moment it
// arrives (no hand-off to another thread: one wake-up less per cycle). The
// mutex only orders the callback against the final read of the summary.
class AnsweringLane {
 public:
  AnsweringLane(const ControllerNodeOptions& options, const ControllerLaneOptions& lane,
                dds::Participant& participant, StallOnce& stall, spdlog::logger& log)
      : options_(options),
        name_(lane.lane),
        lane_id_(dds::LaneId(lane.lane)),
        topics_(dds::LaneTopicsFor(lane.lane, options.topic_suffix)),
        controller_(core::MakeCompensator(lane.compensator),
                    TrajectoryOfLane(options.scenario, lane.lane), options.scenario.servo_period_s,
                    options.scenario.Cycles(),
                    JointOfLane(options.scenario, lane.lane).torque_limit_nm, options.recovery),
        command_writer_(participant, topics_.torque_command, {options.qos.writer_profile, {}}),
        diagnostics_writer_(participant, topics_.diagnostics, {options.qos.writer_profile, {}}),
        stall_(stall),
        log_(log) {
    if (!options.record_dir.empty()) {
      recorded_commands_.reserve(options.scenario.Cycles());
      recorded_diagnostics_.reserve(options.scenario.Cycles());
    }
    if (!options.timing_dir.empty()) {
      timing_ = dds::LoopTimingLog(
          {"state_received_ns", "compute_start_ns", "compute_stop_ns", "command_written_ns"},
          options.scenario.Cycles());
    }
  }

  // The reader goes first: its callback uses everything else here.
  ~AnsweringLane() { state_reader_.reset(); }
  AnsweringLane(const AnsweringLane&) = delete;
  AnsweringLane& operator=(const AnsweringLane&) = delete;

  // Before anything is answered, every reader that must see the answers is
  // matched (the joint waits for the state reader before publishing state 0).
  bool WaitForAnswerReaders(std::chrono::milliseconds timeout) {
    return command_writer_.WaitForReaders(options_.command_readers, timeout) &&
           diagnostics_writer_.WaitForReaders(options_.diagnostics_readers, timeout);
  }

  void CreateStateReader(dds::Participant& participant) {
    dds::ReaderOptions reader_options;
    reader_options.profile = options_.qos.reader_profile;
    reader_options.mode = dds::ReceiveMode::kCallback;
    reader_options.on_sample = [this](const void* sample, std::uint64_t source_id) {
      OnState(*static_cast<const JointState*>(sample), source_id);
    };
    state_reader_ = std::make_unique<dds::Reader<wire::JointStatePubSubType>>(
        participant, topics_.joint_state, reader_options);
  }

  // The main thread's view of the lane: lost, back, finished.
  struct Watch {
    bool finished{false};
    bool seen_state{false};
    double quiet_s{0.0};
  };
  Watch Check(std::int64_t now_ns) {
    Watch w;
    w.finished = completed_.load();
    w.seen_state = seen_state_.load();
    w.quiet_s = static_cast<double>(now_ns - last_state_ns_.load()) * 1e-9;
    if (w.finished || !w.seen_state) return w;
    const dds::EndpointCounters& c = state_reader_->counters();
    const bool liveliness_lost = c.not_alive_writers.load() > 0 && c.alive_writers.load() == 0;
    if (w.quiet_s < 0.1 && !liveliness_lost) {
      if (lost_) log_.warn("lane {}: joint is back", name_);
      lost_ = false;
    } else if (!lost_ && (liveliness_lost || w.quiet_s > options_.joint_silence_s)) {
      lost_ = true;
      ++joint_losses_;
      log_.warn("lane {}: joint lost ({}; no state for {:.3f} s, last {}); idling", name_,
                liveliness_lost ? "liveliness lost" : "silent", w.quiet_s, last_answered_.load());
    }
    return w;
  }

  bool WaitForJoint(std::chrono::milliseconds timeout) {
    return state_reader_->WaitForWriters(1, timeout);
  }

  // Stops answering; returns the lane's summary and writes its records.
  ControllerLaneSummary Finish() {
    stopped_.store(true);
    std::lock_guard<std::mutex> lock(answering_);
    ControllerLaneSummary s;
    s.lane = name_;
    s.compensator = controller_.compensator().type();
    const LaneControllerCounters& lc = controller_.counters();
    s.answered_states = lc.answered;
    s.skipped_states = lc.skipped;
    s.ignored_states = ignored_other_lane_ + lc.ignored;
    s.repeated_answers = lc.repeated;
    s.joint_restarts = lc.restarts;
    s.clamped_commands = lc.clamped;
    s.not_applied_states = lc.not_applied;
    s.held_states = lc.held;
    s.degraded_answers = lc.degraded;
    s.safe_state_reentries = lc.reentries;
    s.rejected_inputs = controller_.compensator().rejected_inputs();
    s.joint_losses = joint_losses_;
    s.completed = completed_.load();
    if (!options_.record_dir.empty()) {
      const double ts = options_.scenario.servo_period_s;
      dds::WriteTorqueCommandCsv(dds::TorqueCommandCsv(options_.record_dir, name_),
                                 recorded_commands_, ts);
      dds::WriteDiagnosticsCsv(dds::DiagnosticsCsv(options_.record_dir, name_),
                               recorded_diagnostics_, ts);
    }
    if (timing_.enabled()) timing_.Write(dds::ControlTimingCsv(options_.timing_dir, name_));
    return s;
  }

  void Drain() {
    command_writer_.entity().wait_for_acknowledgments(eprosima::fastrtps::Duration_t(2, 0));
    diagnostics_writer_.entity().wait_for_acknowledgments(eprosima::fastrtps::Duration_t(2, 0));
  }

  const std::string& name() const { return name_; }
  const std::string type() const { return controller_.compensator().type(); }

 private:
  void OnState(const JointState& s, std::uint64_t source_id) {
    const std::int64_t received_ns = timing_.enabled() ? dds::SteadyClockNs() : 0;
    std::lock_guard<std::mutex> lock(answering_);
    if (stopped_.load() || completed_.load()) return;
    Handle(s, source_id, received_ns);
    last_state_ns_.store(dds::SteadyClockNs());
    seen_state_.store(true);
  }

  void Handle(const JointState& s, std::uint64_t source_id, std::int64_t received_ns) {
    if (s.lane_id() != lane_id_) {
      ++ignored_other_lane_;
      return;
    }
    stall_.MaybeStall(static_cast<double>(s.sequence()) * options_.scenario.servo_period_s, name_,
                      s.sequence(), log_);
    const std::uint64_t restarts_before = controller_.counters().restarts;
    const std::int64_t start = dds::SteadyClockNs();
    const LaneAnswer answer = controller_.Update(ToSample(s, source_id));
    const std::int64_t stop = dds::SteadyClockNs();
    if (controller_.counters().restarts != restarts_before) {
      log_.warn("lane {}: a new joint run (state {} from another writer): compensator reset", name_,
                s.sequence());
    }
    switch (answer.action) {
      case LaneAction::kIgnore:
        return;
      case LaneAction::kFinished:
        completed_.store(true);
        return;
      case LaneAction::kRepeat:
        // The joint resent a state it got no answer for: repeat the answer
        // (recomputing would advance the compensator's state a second time).
        command_writer_.Write(command_);
        diagnostics_writer_.Write(diagnostics_);
        return;
      case LaneAction::kAnswer:
        break;
    }
    const std::uint64_t k = answer.answers_sequence;
    command_.answers_sequence(k);
    command_.lane_id(lane_id_);
    command_.torque_nm(answer.torque_nm);
    command_.source_stamp_ns(stop);
    command_.planned_periods(static_cast<std::uint32_t>(answer.planned_periods));
    command_.planned_torque_nm(answer.planned_torque_nm);
    command_writer_.Write(command_);
    if (timing_.enabled()) timing_.Add(k, {received_ns, start, stop, dds::SteadyClockNs()});

    diagnostics_.answers_sequence(k);
    diagnostics_.lane_id(lane_id_);
    diagnostics_.friction_estimate_nm(answer.output.friction_estimate_nm);
    diagnostics_.filtered_error_rad_s(answer.output.filtered_error_rad_s);
    diagnostics_.weight_norm(answer.output.weight_norm);
    diagnostics_.desired_position_rad(answer.desired.position_rad);
    diagnostics_.desired_velocity_rad_s(answer.desired.velocity_rad_s);
    diagnostics_.compute_time_ns(static_cast<double>(stop - start));
    diagnostics_.rejected_inputs(controller_.compensator().rejected_inputs());
    diagnostics_writer_.Write(diagnostics_);
    if (recorded_commands_.size() < recorded_commands_.capacity()) {
      recorded_commands_.push_back(command_);
      recorded_diagnostics_.push_back(diagnostics_);
    }
    last_answered_.store(k);
  }

  const ControllerNodeOptions& options_;
  std::string name_;
  std::uint32_t lane_id_;
  dds::LaneTopics topics_;
  LaneController controller_;
  dds::Writer<wire::TorqueCommandPubSubType> command_writer_;
  dds::Writer<wire::CompensatorDiagnosticsPubSubType> diagnostics_writer_;
  std::unique_ptr<dds::Reader<wire::JointStatePubSubType>> state_reader_;
  StallOnce& stall_;
  spdlog::logger& log_;
  std::mutex answering_;
  TorqueCommand command_;
  CompensatorDiagnostics diagnostics_;
  std::vector<TorqueCommand> recorded_commands_;
  std::vector<CompensatorDiagnostics> recorded_diagnostics_;
  dds::LoopTimingLog timing_;  // --timing (else empty)
  std::uint64_t ignored_other_lane_{0};
  std::atomic<bool> stopped_{false};
  std::atomic<bool> completed_{false};
  std::atomic<bool> seen_state_{false};
  std::atomic<std::int64_t> last_state_ns_{dds::SteadyClockNs()};
  std::atomic<std::uint64_t> last_answered_{0};
  bool lost_{false};  // main thread only
  std::uint64_t joint_losses_{0};
};

}  // namespace

ControllerRunSummary RunControllerNode(const ControllerNodeOptions& options,
                                       dds::ShutdownSignal& shutdown,
                                       std::shared_ptr<spdlog::logger> log) {
  options.scenario.Validate();
  if (options.lanes.empty()) {
    throw core::ConfigError("a controller process needs at least one lane");
  }
  dds::Participant participant(
      {options.domain_id, options.qos.participant_profile, "", options.drop_data_percent}, log);
  StallOnce stall(options.inject_stall);
  std::vector<std::unique_ptr<AnsweringLane>> lanes;
  for (const ControllerLaneOptions& lane : options.lanes) {
    lanes.push_back(std::make_unique<AnsweringLane>(options, lane, participant, stall, *log));
  }
  const std::chrono::milliseconds startup_timeout(
      static_cast<std::int64_t>(options.startup_timeout_s * 1e3));
  for (auto& lane : lanes) {
    if (!lane->WaitForAnswerReaders(startup_timeout)) {
      throw dds::DdsError("lane " + lane->name() + ": " + std::to_string(options.command_readers) +
                          " command and " + std::to_string(options.diagnostics_readers) +
                          " diagnostics readers did not match within " +
                          std::to_string(options.startup_timeout_s) + " s");
    }
  }
  for (auto& lane : lanes) lane->CreateStateReader(participant);
  for (auto& lane : lanes) {
    log->info("lane {}: {} controller up on domain {}, waiting for the joint", lane->name(),
              lane->type(), options.domain_id);
  }
  for (auto& lane : lanes) {
    if (!lane->WaitForJoint(startup_timeout)) {
      throw dds::DdsError("lane " + lane->name() + ": no joint matched within " +
                          std::to_string(options.startup_timeout_s) + " s");
    }
  }

  // The main thread only watches: shutdown, the end of the run, a lost joint.
  // A lane's joint is lost when its state writer loses liveliness (lease of
  // the QoS profile, 50 ms in control_loop.xml) or no state came for
  // joint_silence_s. The lane then idles — nothing to answer, the main
  // thread sleeps in bounded waits — and answers again when its joint is
  // back; the process exits after idle_exit_s without any state. A restarted
  // joint is recognised by LaneController from its new writer, whatever this
  // thread has noticed.
  const dds::MemoryUse at_loop = dds::PrepareLoopMemory(options.memory, *log);
  ControllerRunSummary summary;
  while (!shutdown.requested()) {
    shutdown.WaitFor(std::chrono::milliseconds(50), std::chrono::milliseconds(10));
    const std::int64_t now_ns = dds::SteadyClockNs();
    bool all_finished = true;
    bool any_started = false;
    double least_quiet_s = 1e300;  // over the unfinished lanes
    for (auto& lane : lanes) {
      const AnsweringLane::Watch w = lane->Check(now_ns);
      if (w.finished) continue;
      all_finished = false;
      any_started = any_started || w.seen_state;
      least_quiet_s = std::min(least_quiet_s, w.quiet_s);
    }
    if (all_finished) break;
    if (!any_started) {
      // Matched, but no joint has started: it waits for its other state
      // readers (a recorder can take many seconds to come up). Not a lost
      // joint; the bound is the start-up one.
      if (least_quiet_s > std::max(options.idle_exit_s, options.startup_timeout_s)) {
        summary.stop_reason = "joint never started";
        break;
      }
      continue;
    }
    if (options.idle_exit_s > 0.0 && least_quiet_s > options.idle_exit_s) {
      summary.stop_reason = "joint silent";
      break;
    }
  }
  summary.memory_in_loop = dds::MemoryUseSince(at_loop);
  summary.completed = true;
  for (auto& lane : lanes) {
    summary.lanes.push_back(lane->Finish());
    summary.completed = summary.completed && summary.lanes.back().completed;
  }
  if (summary.stop_reason.empty()) {
    summary.stop_reason = summary.completed ? "joint finished" : "shutdown requested";
  }
  const dds::InjectedLoss loss = participant.injected_loss();
  summary.transport_data_messages = loss.data_messages;
  summary.transport_dropped_messages = loss.dropped_messages;
  if (options.drop_data_percent > 0) {
    log->warn("fault injection dropped {} of {} outgoing DATA messages", loss.dropped_messages,
              loss.data_messages);
  }
  for (auto& lane : lanes) lane->Drain();
  for (const ControllerLaneSummary& s : summary.lanes) {
    log->info(
        "lane {}: controller stopped ({}): answered {}, repeated {}, skipped {}, ignored "
        "{}, rejected inputs {}, joint lost {} time(s), restarted {} time(s), limited to the "
        "torque limit {}, not applied {}, held {} (safe-state entries seen {}), kv lowered for "
        "late commands {}",
        s.lane, summary.stop_reason, s.answered_states, s.repeated_answers, s.skipped_states,
        s.ignored_states, s.rejected_inputs, s.joint_losses, s.joint_restarts, s.clamped_commands,
        s.not_applied_states, s.held_states, s.safe_state_reentries, s.degraded_answers);
  }
  log->info("controller: {}", dds::Describe(summary.memory_in_loop));
  return summary;
}

}  // namespace stiction::controller
