#include "stiction/joint/joint_node.h"

#include <dirent.h>
#include <sched.h>
#include <stiction/wire/stictionPubSubTypes.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdlib>
#include <mutex>
#include <thread>
#include <vector>

#include "stiction/core/errors.h"
#include "stiction/dds/clock.h"
#include "stiction/dds/participant.h"
#include "stiction/dds/reader.h"
#include "stiction/dds/waiter.h"
#include "stiction/dds/wire_csv.h"
#include "stiction/dds/writer.h"
#include "stiction/joint/command_gate.h"

namespace stiction::joint {

namespace {

using wire::JointState;
using wire::JointStatePubSubType;
using wire::TorqueCommand;
using wire::TorqueCommandPubSubType;

// The joint's side of the loop: the plant, the command gate and the state
// message.
class JointLoop {
 public:
  JointLoop(const JointNodeOptions& options, std::shared_ptr<spdlog::logger> log)
      : options_(options),
        log_(std::move(log)),
        plant_(options.scenario.joint, options.scenario.load, options.scenario.drift,
               options.scenario.seed),
        lane_id_(dds::LaneId(options.lane)),
        cycles_(options.scenario.Cycles()),
        gate_(CommandGateParams{
            lane_id_, options.scenario.joint.torque_limit_nm,
            static_cast<std::int64_t>(std::llround(options.safety.command_timeout_s * 1e9)),
            options.safety.rearm_after_commands}) {}

  static GateCommand Plain(const TorqueCommand& cmd) {
    return {cmd.lane_id(), cmd.answers_sequence(), cmd.torque_nm()};
  }

  // Screens a command through the gate; a rejected one is counted and logged
  // (the first 10), never applied.
  CommandVerdict Screen(const TorqueCommand& cmd) {
    const CommandVerdict verdict = gate_.Screen(Plain(cmd), sequence_);
    if (verdict != CommandVerdict::kAccept && verdict != CommandVerdict::kDuplicate &&
        gate_.counters().rejected <= 10) {
      log_->warn("lane {}: command answering {} rejected ({}): torque {}", options_.lane,
                 cmd.answers_sequence(), CommandVerdictName(verdict), cmd.torque_nm());
    }
    return verdict;
  }

  // Copies the gate's counters into the summary.
  void SyncSummary() {
    const GateCounters& c = gate_.counters();
    summary_.applied_commands = c.applied;
    summary_.rejected_commands = c.rejected;
    summary_.duplicate_commands = c.duplicates;
    summary_.late_commands = c.late;
    summary_.missing_commands = c.missing;
    summary_.safe_state_entries = c.safe_state_entries;
  }

  // Fills the state message for the current cycle (draws the encoder noise).
  void FillState(JointState& s) {
    const core::JointState& p = plant_.state();
    s.sequence(sequence_);
    s.sim_time_s(p.time_s);
    s.source_stamp_ns(dds::SteadyClockNs());
    s.measured_position_rad(plant_.MeasurePosition());
    s.true_position_rad(p.position_rad);
    s.true_velocity_rad_s(p.velocity_rad_s);
    s.applied_torque_nm(p.applied_torque_nm);
    s.commanded_torque_nm(p.commanded_torque_nm);
    s.friction_torque_nm(p.friction_nm);
    s.bristle_state_rad(p.bristle_state_rad);
    s.load_torque_nm(p.load_torque_nm);
    std::uint32_t flags = 0;
    if (gate_.safe()) flags |= wire::kFaultSafeState;
    if (p.torque_saturated) flags |= wire::kFaultTorqueSaturated;
    if (gate_.rejected_this_cycle()) flags |= wire::kFaultCommandRejectedLastCycle;
    if (gate_.late_this_cycle()) flags |= wire::kFaultCommandLate;
    if (gate_.missing_this_cycle()) flags |= wire::kFaultCommandMissing;
    if (gate_.controller_lost()) flags |= wire::kFaultControllerLost;
    if (!std::isfinite(p.position_rad) || !std::isfinite(p.velocity_rad_s)) {
      flags |= wire::kFaultNonFiniteState;
    }
    s.fault_flags(flags);
    // The per-cycle flags describe the cycle that just ended; once published
    // they start over for the next one.
    gate_.NextCycle();
    s.lane_id(lane_id_);
    const GateCounters& c = gate_.counters();
    s.late_commands(c.late);
    s.missing_commands(c.missing);
    s.rejected_commands(c.rejected);
    s.applied_commands(c.applied);
  }

  // Publishes and, with --record, keeps the state (the vector is reserved for
  // the whole run, so this does not allocate).
  void Publish(dds::Writer<JointStatePubSubType>& writer, const JointState& s) {
    writer.Write(s);
    if (ros_mirror_ != nullptr) ros_mirror_->OnState(s);
    if (recording_ && record_.size() < record_.capacity()) record_.push_back(s);
  }

  void Step(double torque_nm) {
    plant_.Step(torque_nm, options_.scenario.servo_period_s);
    ++sequence_;
    ++summary_.cycles;
  }

  const JointNodeOptions& options_;
  std::shared_ptr<spdlog::logger> log_;
  core::JointPlant plant_;
  std::uint32_t lane_id_;
  std::uint64_t cycles_;
  CommandGate gate_;
  std::uint64_t sequence_{0};
  JointRunSummary summary_;
  bool recording_{false};
  std::vector<JointState> record_;
  RosJointStatesMirror* ros_mirror_{nullptr};  // null: no ROS 2 mirror
};

// Lockstep, event-driven: the command answering state k is handled on the
// Fast DDS delivery thread the moment it arrives — check, step the plant,
// publish state k+1 — so a cycle costs one hand-off per direction. The main
// thread publishes state 0, resends a state that got no answer within 100 ms,
// and enforces the bound on waiting for an answer.
class LockstepDriver {
 public:
  LockstepDriver(JointLoop& loop, dds::Writer<JointStatePubSubType>& state_writer)
      : loop_(loop), writer_(state_writer) {
    round_trips_us_.reserve(loop.cycles_);
  }

  // Called on the delivery thread for every command.
  void OnCommand(const TorqueCommand& cmd) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (done_ || !started_) return;
    if (loop_.Screen(cmd) != CommandVerdict::kAccept) return;
    if (cmd.answers_sequence() != loop_.sequence_) {  // an older, unseen answer
      loop_.gate_.CountLateUnapplied();
      return;
    }
    loop_.gate_.Apply(JointLoop::Plain(cmd));
    const auto now = std::chrono::steady_clock::now();
    round_trips_us_.push_back(
        static_cast<float>(std::chrono::duration<double, std::micro>(now - sent_).count()));
    loop_.Step(loop_.gate_.TorqueToApply());
    PublishCurrent(now);
    if (loop_.sequence_ >= loop_.cycles_) {  // that was the final state N
      done_ = true;
      loop_.summary_.completed = true;
      loop_.summary_.stop_reason = "duration simulated";
      finished_.notify_all();
    }
  }

  void Run(double lockstep_timeout_s, dds::ShutdownSignal& shutdown) {
    std::unique_lock<std::mutex> lock(mutex_);
    started_ = true;
    PublishCurrent(std::chrono::steady_clock::now());
    std::uint64_t resends = 0;
    const auto bound = std::chrono::duration<double>(lockstep_timeout_s);
    while (!done_) {
      finished_.wait_for(lock, std::chrono::milliseconds(20));
      if (done_) break;
      if (shutdown.requested()) {
        loop_.summary_.stop_reason = "shutdown requested";
        break;
      }
      const auto now = std::chrono::steady_clock::now();
      if (now - sent_ > bound) {
        loop_.summary_.stop_reason = "no command answered state " +
                                     std::to_string(loop_.sequence_) + " within " +
                                     std::to_string(lockstep_timeout_s) + " s";
        break;
      }
      // A state written just as a reader matched can miss it (volatile
      // durability: the reader side may not have matched the writer yet).
      // Resend it; the controller answers a repeat with the answer it
      // already computed, so the run stays deterministic.
      if (now - last_send_ > std::chrono::milliseconds(100)) {
        writer_.Write(state_);
        last_send_ = now;
        ++resends;
      }
    }
    done_ = true;  // no more commands are handled from here on
    if (resends > 0) {
      loop_.log_->warn("lane {}: {} state(s) resent after 100 ms without an answer",
                       loop_.options_.lane, resends);
    }
    if (!round_trips_us_.empty()) {
      std::sort(round_trips_us_.begin(), round_trips_us_.end());
      const auto at = [&](double q) {
        return static_cast<double>(round_trips_us_[static_cast<std::size_t>(
            q * static_cast<double>(round_trips_us_.size() - 1))]);
      };
      loop_.summary_.round_trip_median_us = at(0.5);
      loop_.summary_.round_trip_p99_us = at(0.99);
      loop_.summary_.round_trip_max_us = static_cast<double>(round_trips_us_.back());
    }
  }

 private:
  void PublishCurrent(std::chrono::steady_clock::time_point now) {
    loop_.FillState(state_);
    sent_ = now;
    last_send_ = now;
    loop_.Publish(writer_, state_);
  }

  JointLoop& loop_;
  dds::Writer<JointStatePubSubType>& writer_;
  std::mutex mutex_;
  std::condition_variable finished_;
  bool started_{false};
  bool done_{false};
  JointState state_;
  std::chrono::steady_clock::time_point sent_;
  std::chrono::steady_clock::time_point last_send_;
  std::vector<float> round_trips_us_;
};

// Leaves SCHED_FIFO for SCHED_OTHER on every thread of this process (Fast
// DDS's own threads inherited the policy at creation). Returns whether any
// thread was real-time.
bool LeaveRealtimeScheduling() {
  bool any = false;
  DIR* tasks = opendir("/proc/self/task");
  if (tasks == nullptr) return false;
  while (const dirent* entry = readdir(tasks)) {
    const pid_t tid = static_cast<pid_t>(std::atol(entry->d_name));
    if (tid <= 0) continue;
    const int policy = sched_getscheduler(tid);
    if (policy != SCHED_FIFO && policy != SCHED_RR) continue;
    sched_param normal{};
    normal.sched_priority = 0;
    if (sched_setscheduler(tid, SCHED_OTHER, &normal) == 0) any = true;
  }
  closedir(tasks);
  return any;
}

// Overload: the fraction of late wake-ups over a sliding window of periods.
class OverloadMonitor {
 public:
  OverloadMonitor(int window_periods, double late_fraction)
      : window_(static_cast<std::size_t>(window_periods), 0),
        threshold_(static_cast<std::size_t>(
            std::ceil(late_fraction * static_cast<double>(window_periods)))) {}
  // One period: late or not. True when the window is full and at least the
  // threshold of its periods were late.
  bool Add(bool late) {
    late_in_window_ -= window_[next_];
    window_[next_] = late ? 1 : 0;
    late_in_window_ += window_[next_];
    next_ = (next_ + 1) % window_.size();
    if (filled_ < window_.size()) ++filled_;
    return filled_ == window_.size() && late_in_window_ >= threshold_;
  }
  void Clear() {
    std::fill(window_.begin(), window_.end(), 0);
    late_in_window_ = 0;
    filled_ = 0;
  }
  std::size_t late_in_window() const { return late_in_window_; }

 private:
  std::vector<unsigned char> window_;
  std::size_t threshold_;
  std::size_t next_{0};
  std::size_t filled_{0};
  std::size_t late_in_window_{0};
};

void RunRealtime(JointLoop& loop, dds::Writer<JointStatePubSubType>& state_writer,
                 dds::Reader<TorqueCommandPubSubType>& command_reader, dds::Waiter& waiter,
                 dds::ShutdownSignal& shutdown) {
  const JointNodeOptions& o = loop.options_;
  const std::int64_t period_ns =
      static_cast<std::int64_t>(std::llround(o.scenario.servo_period_s * 1e9));
  const std::int64_t window_ns = static_cast<std::int64_t>(
      std::llround(o.answer_window_fraction * static_cast<double>(period_ns)));
  JointState state;
  std::int64_t start_ns = dds::SteadyClockNs();
  loop.gate_.StartDisarmed(start_ns);  // disarmed until the re-arm rule is met
  bool stall_pending = o.inject_stall.active();
  OverloadMonitor overload(o.overload_window_periods, o.overload_late_fraction);
  while (loop.sequence_ < loop.cycles_ && !shutdown.requested()) {
    // Tick k on an absolute schedule (start + k·Ts), however long the
    // previous cycle took: sample and publish state k, give the controller
    // the answer window, then apply the newest valid command over [t_k, t_k+1]
    // (zero-order hold), as a drive does with a command due within its cycle.
    std::int64_t tick_ns = start_ns + static_cast<std::int64_t>(loop.sequence_) * period_ns;
    timespec tick{};
    tick.tv_sec = static_cast<time_t>(tick_ns / 1000000000LL);
    tick.tv_nsec = static_cast<long>(tick_ns % 1000000000LL);
    clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &tick, nullptr);
    if (stall_pending &&
        static_cast<double>(loop.sequence_) * o.scenario.servo_period_s >= o.inject_stall.at_s) {
      stall_pending = false;
      loop.log_->warn("lane {}: injected stall of {:.0f} ms at cycle {}", o.lane,
                      o.inject_stall.duration_s * 1e3, loop.sequence_);
      std::this_thread::sleep_for(std::chrono::duration<double>(o.inject_stall.duration_s));
    }
    const std::int64_t woke_ns = dds::SteadyClockNs();
    const double lateness_us = static_cast<double>(woke_ns - tick_ns) * 1e-3;
    const bool late = lateness_us > 0.5 * static_cast<double>(period_ns) * 1e-3;
    if (late) ++loop.summary_.late_cycles;
    loop.summary_.max_wakeup_lateness_us =
        std::max(loop.summary_.max_wakeup_lateness_us, lateness_us);
    if (woke_ns - tick_ns > static_cast<std::int64_t>(o.max_catch_up_periods) * period_ns) {
      // The process stood still (a stall, a stop): the backlog is not raced
      // through at full speed; the schedule restarts now.
      const std::int64_t behind = (woke_ns - tick_ns) / period_ns;
      ++loop.summary_.schedule_resyncs;
      loop.summary_.skipped_periods += static_cast<std::uint64_t>(behind);
      loop.log_->warn("lane {}: {} periods behind schedule at cycle {}: re-based on the present",
                      o.lane, behind, loop.sequence_);
      start_ns = woke_ns - static_cast<std::int64_t>(loop.sequence_) * period_ns;
      tick_ns = woke_ns;
    }
    // The first overload window starts once discovery is over (the other
    // nodes' SCHED_FIFO start-up work delays every tick of the first second
    // on a loaded machine; that is not this loop failing its period).
    if (loop.sequence_ >= static_cast<std::uint64_t>(o.overload_window_periods) &&
        overload.Add(late)) {
      if (!loop.summary_.stepped_down) {
        loop.summary_.stepped_down = true;
        const bool was_realtime = LeaveRealtimeScheduling();
        loop.log_->error("lane {}: OVERLOAD at cycle {}: {} of the last {} wake-ups were late; {}",
                         o.lane, loop.sequence_, overload.late_in_window(),
                         o.overload_window_periods,
                         was_realtime ? "left SCHED_FIFO (the machine stays usable), going on"
                                      : "going on at normal priority");
        overload.Clear();
      } else {
        loop.summary_.overloaded = true;
        loop.log_->error(
            "lane {}: OVERLOAD at cycle {}: {} of the last {} wake-ups late again; stopping "
            "(this machine cannot keep a {:.3f} ms period for this many lanes)",
            o.lane, loop.sequence_, overload.late_in_window(), o.overload_window_periods,
            o.scenario.servo_period_s * 1e3);
        break;
      }
    }

    loop.FillState(state);
    const std::int64_t write_start_ns = dds::SteadyClockNs();
    loop.Publish(state_writer, state);
    loop.summary_.max_write_us =
        std::max(loop.summary_.max_write_us,
                 static_cast<double>(dds::SteadyClockNs() - write_start_ns) * 1e-3);

    // Wait (bounded by the window) for the answer to this state.
    const std::uint64_t k = loop.sequence_;
    GateCommand newest;
    bool have_new = false;
    while (true) {
      TorqueCommand candidate;
      if (command_reader.latest().Take(candidate)) {
        if (loop.Screen(candidate) == CommandVerdict::kAccept) {
          newest = JointLoop::Plain(candidate);
          have_new = true;
          if (newest.answers_sequence == k) break;  // on time
        }
      }
      const std::int64_t left_ns = tick_ns + window_ns - dds::SteadyClockNs();
      if (left_ns <= 0) break;
      waiter.Wait(std::chrono::nanoseconds(left_ns));
    }
    const std::int64_t now_ns = dds::SteadyClockNs();
    const bool liveliness_lost = command_reader.counters().not_alive_writers.load() > 0 &&
                                 command_reader.counters().alive_writers.load() == 0;
    const SafetyTransition transition =
        loop.gate_.CloseWindow(have_new ? &newest : nullptr, k, now_ns, liveliness_lost);
    if (transition == SafetyTransition::kEnteredSafeState) {
      loop.log_->error(
          "lane {}: SAFE STATE at cycle {}: no valid command for {:.1f} ms{}; applying zero "
          "torque until {} consecutive fresh commands arrive",
          o.lane, k, static_cast<double>(now_ns - loop.gate_.last_valid_ns()) * 1e-6,
          liveliness_lost ? " (controller liveliness lost)" : "", o.safety.rearm_after_commands);
    } else if (transition == SafetyTransition::kArmed) {
      loop.log_->warn("lane {}: armed at cycle {} after {} fresh commands", o.lane, k,
                      loop.gate_.fresh_streak());
    }
    loop.Step(loop.gate_.TorqueToApply());
  }
  if (loop.sequence_ >= loop.cycles_) {
    loop.FillState(state);  // the final state N
    loop.Publish(state_writer, state);
  }
  loop.summary_.completed = loop.sequence_ >= loop.cycles_;
  loop.summary_.stop_reason = loop.summary_.completed    ? "duration simulated"
                              : loop.summary_.overloaded ? "overload"
                                                         : "shutdown requested";
}

}  // namespace

const char* TimingModeName(TimingMode mode) {
  return mode == TimingMode::kLockstep ? "lockstep" : "realtime";
}

void SafetyParams::Validate() const {
  if (!(command_timeout_s > 0.0) || !std::isfinite(command_timeout_s)) {
    throw core::ConfigError("safety.command_timeout_s = " + std::to_string(command_timeout_s) +
                            " must be > 0");
  }
  if (rearm_after_commands < 1) {
    throw core::ConfigError(
        "safety.rearm_after_commands = " + std::to_string(rearm_after_commands) + " must be >= 1");
  }
}

JointRunSummary RunJointNode(const JointNodeOptions& options, dds::ShutdownSignal& shutdown,
                             std::shared_ptr<spdlog::logger> log) {
  options.scenario.Validate();
  options.safety.Validate();
  JointLoop loop(options, log);
  if (!options.record_dir.empty()) {
    loop.recording_ = true;
    loop.record_.reserve(loop.cycles_ + 1);
  }
  const dds::LaneTopics topics = dds::LaneTopicsFor(options.lane, options.topic_suffix);

  dds::Participant participant(
      {options.domain_id, options.qos.participant_profile, "", options.drop_data_percent}, log);
  dds::Writer<JointStatePubSubType> state_writer(participant, topics.joint_state,
                                                 {options.qos.writer_profile, {}});
  std::unique_ptr<RosJointStatesMirror> ros_mirror;  // outlives the command reader
  if (RosMirrorDecimation(options.scenario.servo_period_s, options.ros.rate_hz) > 0) {
    RosMirrorOptions ros = options.ros;
    ros.stamp_clock =
        options.mode == TimingMode::kLockstep ? RosStampClock::kSimulated : RosStampClock::kSystem;
    ros_mirror = std::make_unique<RosJointStatesMirror>(
        participant, ros, options.scenario.servo_period_s, options.lane);
    loop.ros_mirror_ = ros_mirror.get();
    log->info("lane {}: ROS 2 mirror on {} at {} Hz", options.lane, ros_mirror->topic(),
              options.ros.rate_hz);
  }
  std::unique_ptr<LockstepDriver> lockstep;
  dds::ReaderOptions reader_options;
  reader_options.profile = options.qos.reader_profile;
  if (options.mode == TimingMode::kLockstep) {
    lockstep = std::make_unique<LockstepDriver>(loop, state_writer);
    reader_options.mode = dds::ReceiveMode::kCallback;
    LockstepDriver* driver = lockstep.get();
    reader_options.on_sample = [driver](const void* sample, std::uint64_t /*source_id*/) {
      driver->OnCommand(*static_cast<const TorqueCommand*>(sample));
    };
  } else {
    reader_options.mode = dds::ReceiveMode::kLatestBox;
  }
  dds::Reader<TorqueCommandPubSubType> command_reader(participant, topics.torque_command,
                                                      reader_options);
  dds::Waiter waiter;
  waiter.AttachReader(command_reader);

  log->info(
      "lane {}: joint up on domain {} ({} mode, {} cycles of {} ms), waiting for {} state "
      "reader(s) and a controller",
      options.lane, options.domain_id, TimingModeName(options.mode), loop.cycles_,
      options.scenario.servo_period_s * 1e3, options.state_readers);
  const auto startup_deadline =
      std::chrono::steady_clock::now() + std::chrono::duration<double>(options.startup_timeout_s);
  while (state_writer.MatchedReaders() < options.state_readers ||
         command_reader.MatchedWriters() < 1 ||
         (ros_mirror && ros_mirror->MatchedReaders() < options.ros.readers)) {
    if (shutdown.requested()) {
      loop.summary_.stop_reason = "shutdown requested before start";
      return loop.summary_;
    }
    if (state_writer.counters().incompatible_qos.load() > 0 ||
        command_reader.counters().incompatible_qos.load() > 0) {
      throw dds::DdsError("lane " + options.lane +
                          ": a peer has incompatible QoS (see the error above); not starting");
    }
    if (std::chrono::steady_clock::now() > startup_deadline) {
      throw dds::DdsError("lane " + options.lane + ": no controller/readers matched within " +
                          std::to_string(options.startup_timeout_s) + " s (" +
                          std::to_string(state_writer.MatchedReaders()) + " state readers, " +
                          std::to_string(command_reader.MatchedWriters()) + " command writers)");
    }
    shutdown.WaitFor(std::chrono::milliseconds(20), std::chrono::milliseconds(5));
  }
  log->info("lane {}: peers matched, running", options.lane);

  const auto loop_start = std::chrono::steady_clock::now();
  if (options.mode == TimingMode::kLockstep) {
    lockstep->Run(options.lockstep_timeout_s, shutdown);
  } else {
    RunRealtime(loop, state_writer, command_reader, waiter, shutdown);
  }
  loop.summary_.loop_wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - loop_start).count();
  // Let reliable readers (the recorder) get the last samples before leaving.
  state_writer.entity().wait_for_acknowledgments(
      eprosima::fastrtps::Duration_t(static_cast<long double>(options.drain_timeout_s)));
  const dds::InjectedLoss loss = participant.injected_loss();
  loop.summary_.transport_data_messages = loss.data_messages;
  loop.summary_.transport_dropped_messages = loss.dropped_messages;
  if (options.drop_data_percent > 0) {
    log->warn("lane {}: fault injection dropped {} of {} outgoing DATA messages", options.lane,
              loss.dropped_messages, loss.data_messages);
  }
  if (loop.recording_) {
    dds::WriteJointStateCsv(dds::JointStateCsv(options.record_dir, options.lane), loop.record_);
  }
  loop.SyncSummary();
  const JointRunSummary& s = loop.summary_;
  log->info(
      "lane {}: joint stopped ({}) after {} cycles: applied {}, late {}, missing {}, "
      "rejected {}, late wake-ups {}, safe-state entries {}, longest state write {:.0f} us, "
      "schedule re-based {} time(s) ({} periods){}",
      options.lane, s.stop_reason, s.cycles, s.applied_commands, s.late_commands,
      s.missing_commands, s.rejected_commands, s.late_cycles, s.safe_state_entries, s.max_write_us,
      s.schedule_resyncs, s.skipped_periods, s.stepped_down ? ", left SCHED_FIFO (overload)" : "");
  return loop.summary_;
}

}  // namespace stiction::joint
