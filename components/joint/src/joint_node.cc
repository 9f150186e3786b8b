#include "stiction/joint/joint_node.h"

#include <dirent.h>
#include <sched.h>
#include <std_msgs/msg/Float64MultiArrayPubSubTypes.h>
#include <stiction/wire/stictionPubSubTypes.h>
#include <time.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdlib>
#include <mutex>
#include <thread>
#include <type_traits>
#include <vector>

#include "stiction/core/errors.h"
#include "stiction/dds/clock.h"
#include "stiction/dds/loop_timing.h"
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
using RosCommandPubSubType = std_msgs::msg::dds_::Float64MultiArray_PubSubType;
using RosCommandMessage = std_msgs::msg::dds_::Float64MultiArray_;

std::int64_t SystemClockNs() noexcept {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

// The joint of a lane of the scenario (a robot's joints differ).
const core::JointParams& JointOfLane(const core::ScenarioParams& scenario,
                                     const std::string& lane) {
  for (const core::LaneSpec& spec : scenario.lanes) {
    if (spec.name == lane) return spec.joint;
  }
  throw core::ConfigError("lane " + lane + " is not a lane of scenario " + scenario.name);
}

static_assert(std::tuple_size_v<std::decay_t<decltype(TorqueCommand().planned_torque_nm())>> ==
                  std::tuple_size_v<decltype(GateCommand::planned_torque_nm)>,
              "the wire's planned-torque horizon is core::kCommandHorizon long");

GateCommand Plain(const TorqueCommand& cmd) {
  // planned_periods is passed as sent: the gate rejects a plan longer than
  // the horizon, as it rejects a non-finite planned torque.
  GateCommand plain{cmd.lane_id(), cmd.answers_sequence(), cmd.torque_nm(), cmd.planned_periods(),
                    cmd.planned_torque_nm()};
  return plain;
}

// The quantiles of a run's round trips [µs] (the vector is sorted).
void RoundTripQuantiles(std::vector<float>& us, double& median, double& p99, double& max) {
  if (us.empty()) return;
  std::sort(us.begin(), us.end());
  const auto at = [&](double q) {
    return static_cast<double>(
        us[static_cast<std::size_t>(q * static_cast<double>(us.size() - 1))]);
  };
  median = at(0.5);
  p99 = at(0.99);
  max = static_cast<double>(us.back());
}

class LockstepDriver;

// The joint process: its lanes, their DDS endpoints, the records, the
// mirror, and the process-wide summary. One participant carries every lane.
class JointProcess {
 public:
  JointProcess(const JointNodeOptions& options, std::shared_ptr<spdlog::logger> log)
      : options_(options), log_(std::move(log)) {
    lanes_.reserve(options.lanes.size());
    for (const std::string& name : options.lanes) {
      lanes_.emplace_back(options.scenario, JointOfLane(options.scenario, name), name,
                          dds::LaneId(name), options.safety);
    }
    states_.resize(lanes_.size());
    if (!options.record_dir.empty()) {
      records_.resize(lanes_.size());
      for (auto& r : records_) r.reserve(lanes_.front().cycles() + 1);
    }
  }

  // A rejected command is logged (the first 10 of each lane), never applied.
  void LogVerdict(std::size_t i, const TorqueCommand& cmd, CommandVerdict verdict) {
    if (verdict == CommandVerdict::kAccept || verdict == CommandVerdict::kDuplicate) return;
    if (lanes_[i].gate().counters().rejected > 10) return;
    log_->warn("lane {}: command answering {} rejected ({}): torque {}", lanes_[i].lane(),
               cmd.answers_sequence(), CommandVerdictName(verdict), cmd.torque_nm());
  }

  // Fills and publishes the current state of every lane (and keeps it with
  // --record: the vectors are reserved for the whole run, no allocation), then
  // the mirror's message of the cycle (--interface ros2: the only one).
  void PublishAll() {
    const std::int64_t start_ns = dds::SteadyClockNs();
    published_ns_ = start_ns;
    for (std::size_t i = 0; i < lanes_.size(); ++i) {
      lanes_[i].FillState(states_[i], dds::SteadyClockNs());
      if (!state_writers_.empty()) state_writers_[i]->Write(states_[i]);
      if (!state_written_ns_.empty()) state_written_ns_[i] = dds::SteadyClockNs();
      if (!records_.empty() && records_[i].size() < records_[i].capacity()) {
        records_[i].push_back(states_[i]);
      }
    }
    if (ros_mirror_) ros_mirror_->OnStates(states_.data(), states_.size());
    summary_.max_write_us = std::max(summary_.max_write_us,
                                     static_cast<double>(dds::SteadyClockNs() - start_ns) * 1e-3);
  }

  void StepAll() {
    for (JointLane& lane : lanes_) lane.Step();
  }

  // --interface ros2, on a delivery thread for every effort command: checked
  // (size, finite, age by its source timestamp), counted, the first of each
  // kind of refusal logged, and handed to the loop as a fixed-size copy.
  void OnRosCommand(const RosCommandMessage& m, const eprosima::fastdds::dds::SampleInfo& info) {
    RosEffortCommand c;
    c.received_ns = dds::SteadyClockNs();
    const std::vector<double>& data = m.data();
    c.size = static_cast<std::uint32_t>(std::min<std::size_t>(data.size(), UINT32_MAX));
    const std::int64_t age_ns = std::max<std::int64_t>(
        0, SystemClockNs() - static_cast<std::int64_t>(info.source_timestamp.to_ns()));
    c.verdict = CheckRosCommand(
        data.data(), data.size(), lanes_.size(), age_ns,
        static_cast<std::int64_t>(std::llround(options_.safety.command_timeout_s * 1e9)));
    for (std::size_t i = 0; i < std::min(data.size(), kMaxRosJoints); ++i) {
      c.effort_nm[i] = data[i];
    }
    ros_received_.fetch_add(1);
    const std::size_t kind = static_cast<std::size_t>(c.verdict);
    ros_by_verdict_[kind].fetch_add(1);
    if (c.verdict != RosCommandVerdict::kAccept && !ros_logged_[kind].exchange(true)) {
      log_->warn(
          "ros2: effort command on {} rejected ({}: {} value(s) for {} joint(s), {:.1f} ms "
          "old); further commands of this kind are counted, not logged",
          options_.ros_robot.command_topic, RosCommandVerdictName(c.verdict), data.size(),
          lanes_.size(), static_cast<double>(age_ns) * 1e-6);
    }
    ros_box_.Set(c);
  }

  RosCommandCounters RosCounters() const {
    RosCommandCounters c;
    c.received = ros_received_.load();
    c.accepted = ros_by_verdict_[static_cast<std::size_t>(RosCommandVerdict::kAccept)].load();
    c.wrong_size = ros_by_verdict_[static_cast<std::size_t>(RosCommandVerdict::kWrongSize)].load();
    c.not_finite = ros_by_verdict_[static_cast<std::size_t>(RosCommandVerdict::kNotFinite)].load();
    c.too_old = ros_by_verdict_[static_cast<std::size_t>(RosCommandVerdict::kTooOld)].load();
    c.before_state = ros_before_state_;
    return c;
  }

  bool finished() const { return lanes_.front().finished(); }
  std::uint64_t sequence() const { return lanes_.front().sequence(); }
  std::uint64_t cycles() const { return lanes_.front().cycles(); }
  // A name for the log: the lane, or "3 lanes (a, b, c)".
  std::string name() const {
    if (lanes_.size() == 1) return lanes_.front().lane();
    std::string all;
    for (const JointLane& lane : lanes_) all += (all.empty() ? "" : ", ") + lane.lane();
    return std::to_string(lanes_.size()) + " lanes (" + all + ")";
  }

  const JointNodeOptions& options_;
  std::shared_ptr<spdlog::logger> log_;
  std::vector<JointLane> lanes_;
  std::vector<JointState> states_;  // the current state of every lane (resends)
  std::vector<std::vector<JointState>> records_;
  // Destroyed in reverse: the readers (whose callbacks drive the lockstep
  // driver) go first, then the driver, the mirror and the writers.
  std::vector<std::unique_ptr<dds::Writer<JointStatePubSubType>>> state_writers_;
  std::unique_ptr<RosJointStatesMirror> ros_mirror_;
  std::unique_ptr<LockstepDriver> lockstep_;
  std::vector<std::unique_ptr<dds::Reader<TorqueCommandPubSubType>>> command_readers_;
  JointRunSummary summary_;
  std::int64_t published_ns_{0};  // steady time of the last PublishAll()
  // --timing: when each lane's last state write returned (else empty).
  std::vector<std::int64_t> state_written_ns_;
  // --interface ros2: the box the effort listener fills, what the loop took
  // last, the counters, and the reader (last: it goes first, before anything
  // its listener touches).
  dds::LatestBox<RosEffortCommand> ros_box_;
  RosEffortCommand ros_taken_;
  std::uint64_t ros_decimation_{1};
  std::atomic<std::uint64_t> ros_received_{0};
  std::array<std::atomic<std::uint64_t>, kRosCommandVerdicts> ros_by_verdict_{};
  std::array<std::atomic<bool>, kRosCommandVerdicts> ros_logged_{};  // by RosCommandVerdict
  std::uint64_t ros_before_state_{0};                                // the loop's own
  std::unique_ptr<dds::Reader<RosCommandPubSubType>> ros_command_reader_;
};

// Lockstep, event-driven, every lane in step: the commands answering state k
// are handled on the Fast DDS delivery thread the moment they arrive; the one
// that completes cycle k (every lane answered) steps every plant and
// publishes state k+1 of every lane — a cycle costs one hand-off per
// direction and lane. The main thread publishes state 0, resends a lane's
// state that got no answer within 100 ms, and enforces the bound on waiting.
class LockstepDriver {
 public:
  explicit LockstepDriver(JointProcess& process)
      : p_(process),
        answered_(process.lanes_.size(), 0),
        lane_round_trips_us_(process.lanes_.size()) {
    round_trips_us_.reserve(process.cycles());
    for (auto& r : lane_round_trips_us_) r.reserve(process.cycles());
    if (!process.options_.timing_dir.empty()) {
      const std::size_t n = process.lanes_.size();
      p_.state_written_ns_.assign(n, 0);
      received_ns_.assign(n, 0);
      taken_ns_.assign(n, 0);
      for (std::size_t i = 0; i < n; ++i) {
        timing_.emplace_back(
            std::vector<std::string>{"state_write_ns", "state_written_ns", "command_received_ns",
                                     "command_taken_ns", "stepped_ns"},
            process.cycles() + 1);
      }
    }
  }

  // Called on a delivery thread for every command of lane i.
  void OnCommand(std::size_t i, const TorqueCommand& cmd) {
    const std::int64_t received_ns = timing_.empty() ? 0 : dds::SteadyClockNs();
    std::lock_guard<std::mutex> lock(mutex_);
    if (done_ || !started_) return;
    CommandVerdict verdict = CommandVerdict::kAccept;
    const bool applied = p_.lanes_[i].OfferLockstep(Plain(cmd), &verdict);
    p_.LogVerdict(i, cmd, verdict);
    if (!applied) return;
    const auto now = std::chrono::steady_clock::now();
    lane_round_trips_us_[i].push_back(MicrosSince(now));
    answered_[i] = 1;
    if (!timing_.empty()) {
      received_ns_[i] = received_ns;
      taken_ns_[i] =
          std::chrono::duration_cast<std::chrono::nanoseconds>(now.time_since_epoch()).count();
    }
    if (++answered_count_ < answered_.size()) return;
    round_trips_us_.push_back(MicrosSince(now));
    p_.StepAll();
    if (!timing_.empty()) {
      const std::int64_t stepped_ns = dds::SteadyClockNs();
      for (std::size_t j = 0; j < timing_.size(); ++j) {
        const JointState& s = p_.states_[j];
        timing_[j].Add(s.sequence(), {s.source_stamp_ns(), p_.state_written_ns_[j], received_ns_[j],
                                      taken_ns_[j], stepped_ns});
      }
    }
    PublishCurrent(now);
    if (p_.finished()) {  // that was the final state N
      done_ = true;
      p_.summary_.completed = true;
      p_.summary_.stop_reason = "duration simulated";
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
        p_.summary_.stop_reason = "shutdown requested";
        break;
      }
      const auto now = std::chrono::steady_clock::now();
      if (now - sent_ > bound) {
        p_.summary_.stop_reason = "no command answered state " + std::to_string(p_.sequence()) +
                                  " of lane " + FirstUnanswered() + " within " +
                                  std::to_string(lockstep_timeout_s) + " s";
        break;
      }
      // A state written just as a reader matched can miss it (volatile
      // durability: the reader side may not have matched the writer yet).
      // Resend the unanswered lanes' states; the controller answers a repeat
      // with the answer it already computed, so the run stays deterministic.
      if (now - last_send_ > std::chrono::milliseconds(100)) {
        for (std::size_t i = 0; i < answered_.size(); ++i) {
          if (answered_[i] != 0) continue;
          p_.state_writers_[i]->Write(p_.states_[i]);
          ++resends;
        }
        last_send_ = now;
      }
    }
    done_ = true;  // no more commands are handled from here on
    if (resends > 0) {
      p_.log_->warn("{}: {} state(s) resent after 100 ms without an answer", p_.name(), resends);
    }
    JointRunSummary& s = p_.summary_;
    RoundTripQuantiles(round_trips_us_, s.round_trip_median_us, s.round_trip_p99_us,
                       s.round_trip_max_us);
    for (std::size_t i = 0; i < s.lanes.size(); ++i) {
      RoundTripQuantiles(lane_round_trips_us_[i], s.lanes[i].round_trip_median_us,
                         s.lanes[i].round_trip_p99_us, s.lanes[i].round_trip_max_us);
    }
  }

  // --timing: writes DIR/<lane>.joint_timing.csv of every lane (after Run()).
  void WriteTiming(const std::string& dir) const {
    for (std::size_t i = 0; i < timing_.size(); ++i) {
      timing_[i].Write(dds::JointTimingCsv(dir, p_.lanes_[i].lane()));
    }
  }

 private:
  float MicrosSince(std::chrono::steady_clock::time_point now) const {
    return static_cast<float>(std::chrono::duration<double, std::micro>(now - sent_).count());
  }

  std::string FirstUnanswered() const {
    for (std::size_t i = 0; i < answered_.size(); ++i) {
      if (answered_[i] == 0) return p_.lanes_[i].lane();
    }
    return "?";
  }

  void PublishCurrent(std::chrono::steady_clock::time_point now) {
    std::fill(answered_.begin(), answered_.end(), 0);
    answered_count_ = 0;
    sent_ = now;
    last_send_ = now;
    p_.PublishAll();
  }

  JointProcess& p_;
  // --timing: one log per lane, and the current cycle's stamps of each lane.
  std::vector<dds::LoopTimingLog> timing_;
  std::vector<std::int64_t> received_ns_;
  std::vector<std::int64_t> taken_ns_;
  std::mutex mutex_;
  std::condition_variable finished_;
  bool started_{false};
  bool done_{false};
  std::vector<unsigned char> answered_;  // lane i answered the current state
  std::size_t answered_count_{0};
  std::chrono::steady_clock::time_point sent_;
  std::chrono::steady_clock::time_point last_send_;
  std::vector<float> round_trips_us_;
  std::vector<std::vector<float>> lane_round_trips_us_;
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

// Logs what the end of lane i's answer window of cycle k changed.
void LogTransition(const JointProcess& p, const JointLane& lane, SafetyTransition transition,
                   std::uint64_t k, std::int64_t now_ns, bool liveliness_lost) {
  if (transition == SafetyTransition::kEnteredSafeState) {
    p.log_->error(
        "lane {}: SAFE STATE at cycle {}: no valid command for {:.1f} ms{}; applying zero "
        "torque until {} consecutive fresh commands arrive",
        lane.lane(), k, static_cast<double>(now_ns - lane.gate().last_valid_ns()) * 1e-6,
        liveliness_lost ? " (controller liveliness lost)" : "",
        p.options_.safety.rearm_after_commands);
  } else if (transition == SafetyTransition::kArmed) {
    p.log_->warn("lane {}: armed at cycle {} after {} fresh commands", lane.lane(), k,
                 lane.gate().fresh_streak());
  }
}

// stiction's topics: waits (until `window_end_ns`) for every lane's answer to
// state k, then closes every lane's window.
void NativeAnswerWindow(JointProcess& p, dds::Waiter& waiter, std::uint64_t k,
                        std::int64_t window_end_ns) {
  const std::size_t n = p.lanes_.size();
  std::size_t on_time = 0;
  while (true) {
    for (std::size_t i = 0; i < n; ++i) {
      JointLane& lane = p.lanes_[i];
      if (lane.answered_on_time()) continue;
      TorqueCommand candidate;
      if (!p.command_readers_[i]->latest().Take(candidate)) continue;
      CommandVerdict verdict = CommandVerdict::kAccept;
      if (lane.OfferRealtime(Plain(candidate), &verdict)) ++on_time;
      p.LogVerdict(i, candidate, verdict);
    }
    if (on_time == n) break;
    const std::int64_t left_ns = window_end_ns - dds::SteadyClockNs();
    if (left_ns <= 0) break;
    waiter.Wait(std::chrono::nanoseconds(left_ns));
  }
  const std::int64_t now_ns = dds::SteadyClockNs();
  for (std::size_t i = 0; i < n; ++i) {
    JointLane& lane = p.lanes_[i];
    const dds::EndpointCounters& c = p.command_readers_[i]->counters();
    const bool liveliness_lost = c.not_alive_writers.load() > 0 && c.alive_writers.load() == 0;
    LogTransition(p, lane, lane.CloseWindow(now_ns, liveliness_lost), k, now_ns, liveliness_lost);
  }
}

// --interface ros2. A ROS 2 effort command answers no sequence number: the
// one taken in cycle k is applied in cycle k (GateCommand::answers_sequence
// = k), through each lane's gate (torque limit, safe state, re-arm). In a
// cycle that published a JointState the joint waits (until `window_end_ns`)
// for a command received after that state was written, and applies the
// newest one it has then (a command from before the state is counted in
// RosCommandCounters::before_state); a cycle with no new command is missing.
// Between published states (--ros-rate-hz below the servo rate) it takes a
// new command without waiting and holds the last one otherwise: nothing is
// missing there.
void RosAnswerWindow(JointProcess& p, dds::Waiter& waiter, std::uint64_t k,
                     std::int64_t window_end_ns) {
  const bool state_cycle = k % p.ros_decimation_ == 0;
  RosEffortCommand& c = p.ros_taken_;
  bool taken = false;
  while (true) {
    if (p.ros_box_.Take(c)) {
      taken = true;
      if (!state_cycle || c.received_ns >= p.published_ns_) break;
    }
    if (!state_cycle) break;
    const std::int64_t left_ns = window_end_ns - dds::SteadyClockNs();
    if (left_ns <= 0) break;
    waiter.Wait(std::chrono::nanoseconds(left_ns));
  }
  if (taken) {
    if (c.verdict != RosCommandVerdict::kAccept) {
      for (JointLane& lane : p.lanes_) lane.Reject();
    } else {
      if (state_cycle && c.received_ns < p.published_ns_) ++p.ros_before_state_;
      for (std::size_t i = 0; i < p.lanes_.size(); ++i) {
        JointLane& lane = p.lanes_[i];
        CommandVerdict verdict = CommandVerdict::kAccept;
        // A Float64MultiArray carries no planned-torque horizon: while
        // commands are missing the joint holds this effort.
        lane.OfferRealtime({lane.lane_id(), k, c.effort_nm[i]}, &verdict);
        if (verdict != CommandVerdict::kAccept && lane.gate().counters().rejected <= 10) {
          p.log_->warn("lane {}: ROS 2 effort {} rejected ({})", lane.lane(), c.effort_nm[i],
                       CommandVerdictName(verdict));
        }
      }
    }
  }
  if (!state_cycle && !taken) return;  // holds the last command
  const std::int64_t now_ns = dds::SteadyClockNs();
  const dds::EndpointCounters& counters = p.ros_command_reader_->counters();
  const bool liveliness_lost =
      counters.not_alive_writers.load() > 0 && counters.alive_writers.load() == 0;
  for (JointLane& lane : p.lanes_) {
    LogTransition(p, lane, lane.CloseWindow(now_ns, liveliness_lost), k, now_ns, liveliness_lost);
  }
}

void RunRealtime(JointProcess& p, dds::Waiter& waiter, dds::ShutdownSignal& shutdown) {
  const JointNodeOptions& o = p.options_;
  JointRunSummary& summary = p.summary_;
  const std::int64_t period_ns =
      static_cast<std::int64_t>(std::llround(o.scenario.servo_period_s * 1e9));
  const std::int64_t window_ns = static_cast<std::int64_t>(
      std::llround(o.answer_window_fraction * static_cast<double>(period_ns)));
  std::int64_t start_ns = dds::SteadyClockNs();
  for (JointLane& lane : p.lanes_) lane.StartDisarmed(start_ns);  // armed by the re-arm rule
  bool stall_pending = o.inject_stall.active();
  OverloadMonitor overload(o.overload_window_periods, o.overload_late_fraction);
  while (!p.finished() && !shutdown.requested()) {
    // Tick k on an absolute schedule (start + k·Ts), however long the
    // previous cycle took: sample and publish state k of every lane, give the
    // controllers the answer window, then apply each lane's newest valid
    // command over [t_k, t_k+1] (zero-order hold), as a drive does with a
    // command due within its cycle.
    const std::uint64_t k = p.sequence();
    std::int64_t tick_ns = start_ns + static_cast<std::int64_t>(k) * period_ns;
    timespec tick{};
    tick.tv_sec = static_cast<time_t>(tick_ns / 1000000000LL);
    tick.tv_nsec = static_cast<long>(tick_ns % 1000000000LL);
    clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &tick, nullptr);
    if (stall_pending &&
        static_cast<double>(k) * o.scenario.servo_period_s >= o.inject_stall.at_s) {
      stall_pending = false;
      p.log_->warn("{}: injected stall of {:.0f} ms at cycle {}", p.name(),
                   o.inject_stall.duration_s * 1e3, k);
      std::this_thread::sleep_for(std::chrono::duration<double>(o.inject_stall.duration_s));
    }
    const std::int64_t woke_ns = dds::SteadyClockNs();
    const double lateness_us = static_cast<double>(woke_ns - tick_ns) * 1e-3;
    const bool late = lateness_us > 0.5 * static_cast<double>(period_ns) * 1e-3;
    if (late) ++summary.late_cycles;
    summary.max_wakeup_lateness_us = std::max(summary.max_wakeup_lateness_us, lateness_us);
    std::int64_t missed_periods = late ? 1 : 0;  // for the overload monitor
    if (woke_ns - tick_ns > static_cast<std::int64_t>(o.max_catch_up_periods) * period_ns) {
      // The process stood still (a stall, a stop): the backlog is not raced
      // through at full speed; the schedule restarts now.
      const std::int64_t behind = (woke_ns - tick_ns) / period_ns;
      // As late as the old 20-period race would have counted them; a longer
      // stand-still is a stall, not an overload.
      missed_periods = std::min<std::int64_t>(behind, 20);
      ++summary.schedule_resyncs;
      summary.skipped_periods += static_cast<std::uint64_t>(behind);
      p.log_->warn("{}: {} periods behind schedule at cycle {}: re-based on the present", p.name(),
                   behind, k);
      start_ns = woke_ns - static_cast<std::int64_t>(k) * period_ns;
      tick_ns = woke_ns;
    }
    // The first overload window starts once discovery is over (the other
    // nodes' SCHED_FIFO start-up work delays every tick of the first second
    // on a loaded machine; that is not this loop failing its period).
    bool overloaded = false;
    if (k >= static_cast<std::uint64_t>(o.overload_window_periods)) {
      for (std::int64_t i = 0; i < std::max<std::int64_t>(missed_periods, 1); ++i) {
        overloaded = overload.Add(missed_periods > 0) || overloaded;
      }
    }
    if (overloaded) {
      if (!summary.stepped_down) {
        summary.stepped_down = true;
        const bool was_realtime = LeaveRealtimeScheduling();
        p.log_->error("{}: OVERLOAD at cycle {}: {} of the last {} wake-ups were late; {}",
                      p.name(), k, overload.late_in_window(), o.overload_window_periods,
                      was_realtime ? "left SCHED_FIFO (the machine stays usable), going on"
                                   : "going on at normal priority");
        overload.Clear();
      } else {
        summary.overloaded = true;
        p.log_->error(
            "{}: OVERLOAD at cycle {}: {} of the last {} wake-ups late again; stopping "
            "(this machine cannot keep a {:.3f} ms period for this many lanes)",
            p.name(), k, overload.late_in_window(), o.overload_window_periods,
            o.scenario.servo_period_s * 1e3);
        break;
      }
    }

    p.PublishAll();
    if (p.ros_command_reader_) {
      RosAnswerWindow(p, waiter, k, tick_ns + window_ns);
    } else {
      NativeAnswerWindow(p, waiter, k, tick_ns + window_ns);
    }
    p.StepAll();
  }
  if (p.finished()) p.PublishAll();  // the final state N
  summary.completed = p.finished();
  summary.stop_reason = summary.completed    ? "duration simulated"
                        : summary.overloaded ? "overload"
                                             : "shutdown requested";
}

}  // namespace

const char* TimingModeName(TimingMode mode) {
  return mode == TimingMode::kLockstep ? "lockstep" : "realtime";
}

JointLaneCounters JointRunSummary::Total() const {
  JointLaneCounters t;
  for (const JointLaneSummary& lane : lanes) {
    const JointLaneCounters& c = lane.counters;
    t.cycles = std::max(t.cycles, c.cycles);
    t.applied_commands += c.applied_commands;
    t.late_commands += c.late_commands;
    t.missing_commands += c.missing_commands;
    t.rejected_commands += c.rejected_commands;
    t.duplicate_commands += c.duplicate_commands;
    t.safe_state_entries += c.safe_state_entries;
  }
  return t;
}

namespace {

std::string RosJointNames(const JointNodeOptions& o) {
  const std::vector<std::string>& names = o.ros.joint_names.empty() ? o.lanes : o.ros.joint_names;
  std::string all;
  for (const std::string& n : names) all += (all.empty() ? "" : ", ") + n;
  return all;
}

// interface kRos2: what the loop needs before anything is created.
void ValidateRos2(const JointNodeOptions& o) {
  if (o.mode != TimingMode::kRealtime) {
    throw core::ValidationError(
        "mode",
        "interface ros2 runs in real time only (mode realtime): ROS 2 effort commands carry "
        "no sequence number for a lockstep joint to wait for");
  }
  if (RosMirrorDecimation(o.scenario.servo_period_s, o.ros.rate_hz) == 0) {
    throw core::ValidationError("ros.rate_hz",
                                "ros.rate_hz = 0: with interface ros2 the joint states are what "
                                "the controller reads; give a rate > 0");
  }
  if (o.lanes.size() > kMaxRosJoints) {
    throw core::ValidationError(
        "lanes", "lanes: interface ros2 takes at most " + std::to_string(kMaxRosJoints) +
                     " joints per process, not " + std::to_string(o.lanes.size()));
  }
  if (o.ros.topic.empty()) {
    throw core::ValidationError("ros.topic", "ros.topic must not be empty");
  }
  if (o.ros_robot.command_topic.empty()) {
    throw core::ValidationError("ros_robot.command_topic",
                                "ros_robot.command_topic must not be empty");
  }
}

}  // namespace

JointRunSummary RunJointNode(const JointNodeOptions& options, dds::ShutdownSignal& shutdown,
                             std::shared_ptr<spdlog::logger> log) {
  options.scenario.Validate();
  options.safety.Validate();
  if (options.lanes.empty()) throw core::ConfigError("a joint process needs at least one lane");
  const bool ros2 = options.interface == JointInterface::kRos2;
  if (ros2) ValidateRos2(options);
  if (!options.timing_dir.empty() && options.mode != TimingMode::kLockstep) {
    throw core::ConfigError("--timing stamps lockstep cycles only (--mode lockstep)");
  }
  dds::Participant participant(  // outlives every endpoint of `p`
      {options.domain_id, options.qos.participant_profile, "", options.drop_data_percent}, log);
  JointProcess p(options, log);
  const std::string name = p.name();
  for (const std::string& lane : ros2 ? std::vector<std::string>{} : options.lanes) {
    const dds::LaneTopics topics = dds::LaneTopicsFor(lane, options.topic_suffix);
    p.state_writers_.push_back(std::make_unique<dds::Writer<JointStatePubSubType>>(
        participant, topics.joint_state, dds::WriterOptions{options.qos.writer_profile, {}}));
  }
  if (RosMirrorDecimation(options.scenario.servo_period_s, options.ros.rate_hz) > 0) {
    RosMirrorOptions ros = options.ros;
    ros.stamp_clock =
        options.mode == TimingMode::kLockstep ? RosStampClock::kSimulated : RosStampClock::kSystem;
    p.ros_mirror_ = std::make_unique<RosJointStatesMirror>(
        participant, ros, options.scenario.servo_period_s, options.lanes);
    p.ros_decimation_ = RosMirrorDecimation(options.scenario.servo_period_s, options.ros.rate_hz);
    log->info("{}: ROS 2 {} on {} at {} Hz", name, ros2 ? "joint states" : "mirror",
              p.ros_mirror_->topic(), options.ros.rate_hz);
  }
  if (options.mode == TimingMode::kLockstep) p.lockstep_ = std::make_unique<LockstepDriver>(p);
  LockstepDriver* lockstep = p.lockstep_.get();
  if (ros2) {
    dds::ReaderOptions ro;
    ro.profile = options.ros_robot.reader_profile;
    ro.mode = dds::ReceiveMode::kCallback;
    JointProcess* process = &p;
    ro.on_sample_info = [process](const void* sample, const eprosima::fastdds::dds::SampleInfo& i) {
      process->OnRosCommand(*static_cast<const RosCommandMessage*>(sample), i);
    };
    p.ros_command_reader_ = std::make_unique<dds::Reader<RosCommandPubSubType>>(
        participant, options.ros_robot.command_topic, ro);
    log->info("{}: ROS 2 effort commands from {} (joints in lane order: {})", name,
              options.ros_robot.command_topic, RosJointNames(options));
  }
  for (std::size_t i = 0; i < (ros2 ? 0 : options.lanes.size()); ++i) {
    const dds::LaneTopics topics = dds::LaneTopicsFor(options.lanes[i], options.topic_suffix);
    dds::ReaderOptions reader_options;
    reader_options.profile = options.qos.reader_profile;
    if (lockstep) {
      reader_options.mode = dds::ReceiveMode::kCallback;
      LockstepDriver* driver = lockstep;
      reader_options.on_sample = [driver, i](const void* sample, std::uint64_t /*source_id*/) {
        driver->OnCommand(i, *static_cast<const TorqueCommand*>(sample));
      };
    } else {
      reader_options.mode = dds::ReceiveMode::kLatestBox;
    }
    p.command_readers_.push_back(std::make_unique<dds::Reader<TorqueCommandPubSubType>>(
        participant, topics.torque_command, reader_options));
  }
  dds::Waiter waiter;  // declared after `p`: goes before the readers it waits on
  for (auto& reader : p.command_readers_) waiter.AttachReader(*reader);
  if (p.ros_command_reader_) waiter.AttachReader(*p.ros_command_reader_);

  log->info(
      "{}: joint up on domain {} ({} mode, {} cycles of {} ms), waiting for {} state "
      "reader(s) and a controller per lane",
      name, options.domain_id, TimingModeName(options.mode), p.cycles(),
      options.scenario.servo_period_s * 1e3, options.state_readers);
  const auto startup_deadline =
      std::chrono::steady_clock::now() + std::chrono::duration<double>(options.startup_timeout_s);
  while (ros2) {
    if (p.ros_command_reader_->counters().incompatible_qos.load() > 0) {
      throw dds::DdsError(name +
                          ": a ROS 2 command writer has incompatible QoS (see the error "
                          "above); not starting");
    }
    const int readers = p.ros_mirror_->MatchedReaders();
    const int writers = p.ros_command_reader_->MatchedWriters();
    if (readers >= std::max(options.state_readers, options.ros.readers) && writers >= 1) break;
    if (shutdown.requested()) {
      p.summary_.stop_reason = "shutdown requested before start";
      return p.summary_;
    }
    if (std::chrono::steady_clock::now() > startup_deadline) {
      throw dds::DdsError(name + ": no ROS 2 controller matched within " +
                          std::to_string(options.startup_timeout_s) + " s (" +
                          std::to_string(readers) + " reader(s) of " + p.ros_mirror_->topic() +
                          ", " + std::to_string(writers) + " writer(s) of " +
                          options.ros_robot.command_topic + ")");
    }
    shutdown.WaitFor(std::chrono::milliseconds(20), std::chrono::milliseconds(5));
  }
  while (!ros2) {
    std::size_t waiting_for = p.lanes_.size();  // the first lane not matched yet
    for (std::size_t i = 0; i < p.lanes_.size() && waiting_for == p.lanes_.size(); ++i) {
      if (p.state_writers_[i]->MatchedReaders() < options.state_readers ||
          p.command_readers_[i]->MatchedWriters() < 1) {
        waiting_for = i;
      }
      if (p.state_writers_[i]->counters().incompatible_qos.load() > 0 ||
          p.command_readers_[i]->counters().incompatible_qos.load() > 0) {
        throw dds::DdsError("lane " + options.lanes[i] +
                            ": a peer has incompatible QoS (see the error above); not starting");
      }
    }
    const bool mirror_waiting =
        p.ros_mirror_ && p.ros_mirror_->MatchedReaders() < options.ros.readers;
    if (waiting_for == p.lanes_.size() && !mirror_waiting) break;
    if (shutdown.requested()) {
      p.summary_.stop_reason = "shutdown requested before start";
      return p.summary_;
    }
    if (std::chrono::steady_clock::now() > startup_deadline) {
      if (waiting_for == p.lanes_.size()) {
        throw dds::DdsError(name + ": " + std::to_string(p.ros_mirror_->MatchedReaders()) + " of " +
                            std::to_string(options.ros.readers) +
                            " ROS 2 mirror readers matched within " +
                            std::to_string(options.startup_timeout_s) + " s");
      }
      throw dds::DdsError(
          "lane " + options.lanes[waiting_for] + ": no controller/readers matched within " +
          std::to_string(options.startup_timeout_s) + " s (" +
          std::to_string(p.state_writers_[waiting_for]->MatchedReaders()) + " state readers, " +
          std::to_string(p.command_readers_[waiting_for]->MatchedWriters()) + " command writers)");
    }
    shutdown.WaitFor(std::chrono::milliseconds(20), std::chrono::milliseconds(5));
  }
  log->info("{}: peers matched, running", name);

  const dds::MemoryUse at_loop = dds::PrepareLoopMemory(options.memory, *log);
  const auto loop_start = std::chrono::steady_clock::now();
  p.summary_.lanes.resize(p.lanes_.size());
  if (lockstep) {
    lockstep->Run(options.lockstep_timeout_s, shutdown);
  } else {
    RunRealtime(p, waiter, shutdown);
  }
  JointRunSummary& s = p.summary_;
  s.memory_in_loop = dds::MemoryUseSince(at_loop);
  s.loop_wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - loop_start).count();
  // Let reliable readers (the recorder) get the last samples before leaving.
  for (auto& writer : p.state_writers_) {
    writer->entity().wait_for_acknowledgments(
        eprosima::fastrtps::Duration_t(static_cast<long double>(options.drain_timeout_s)));
  }
  if (ros2) {
    s.ros_commands = p.RosCounters();
    const RosCommandCounters& r = s.ros_commands;
    log->info(
        "ros2: effort commands received {}, accepted {}, rejected {} (wrong size {}, not finite "
        "{}, too old {}), applied before their state {}",
        r.received, r.accepted, r.rejected(), r.wrong_size, r.not_finite, r.too_old,
        r.before_state);
    log->info("ros2: header.stamp = simulated time + {} ns", p.ros_mirror_->stamp_epoch_ns());
  }
  const dds::InjectedLoss loss = participant.injected_loss();
  s.transport_data_messages = loss.data_messages;
  s.transport_dropped_messages = loss.dropped_messages;
  if (options.drop_data_percent > 0) {
    log->warn("{}: fault injection dropped {} of {} outgoing DATA messages", name,
              loss.dropped_messages, loss.data_messages);
  }
  if (lockstep && !options.timing_dir.empty()) lockstep->WriteTiming(options.timing_dir);
  for (std::size_t i = 0; i < p.lanes_.size(); ++i) {
    if (!p.records_.empty()) {
      dds::WriteJointStateCsv(dds::JointStateCsv(options.record_dir, options.lanes[i]),
                              p.records_[i]);
    }
    s.lanes[i].lane = options.lanes[i];
    s.lanes[i].counters = p.lanes_[i].counters();
    const JointLaneCounters& c = s.lanes[i].counters;
    log->info(
        "lane {}: joint stopped ({}) after {} cycles: applied {}, late {}, missing {}, "
        "rejected {}, safe-state entries {}",
        options.lanes[i], s.stop_reason, c.cycles, c.applied_commands, c.late_commands,
        c.missing_commands, c.rejected_commands, c.safe_state_entries);
  }
  log->info(
      "{}: late wake-ups {}, longest state write {:.0f} us, schedule re-based {} time(s) ({} "
      "periods){}",
      name, s.late_cycles, s.max_write_us, s.schedule_resyncs, s.skipped_periods,
      s.stepped_down ? ", left SCHED_FIFO (overload)" : "");
  log->info("{}: {}", name, dds::Describe(s.memory_in_loop));
  return s;
}

}  // namespace stiction::joint
