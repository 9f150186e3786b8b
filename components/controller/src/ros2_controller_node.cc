#include "stiction/controller/ros2_controller_node.h"

#include <sensor_msgs/msg/JointStatePubSubTypes.h>
#include <std_msgs/msg/Float64MultiArrayPubSubTypes.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <mutex>

#include "stiction/controller/joint_group_controller.h"
#include "stiction/core/compensator_params.h"
#include "stiction/core/errors.h"
#include "stiction/dds/clock.h"
#include "stiction/dds/error.h"
#include "stiction/dds/participant.h"
#include "stiction/dds/reader.h"
#include "stiction/dds/writer.h"

namespace stiction::controller {

namespace {

constexpr std::uint64_t kLoggedBadMessages = 10;

const core::LaneSpec* FindLane(const core::ScenarioParams& scenario, const std::string& lane) {
  for (const core::LaneSpec& spec : scenario.lanes) {
    if (spec.name == lane) return &spec;
  }
  return nullptr;
}

std::int64_t StampNs(const builtin_interfaces::msg::dds_::Time_& t) {
  return static_cast<std::int64_t>(t.sec()) * 1000000000LL + static_cast<std::int64_t>(t.nanosec());
}

std::vector<std::string> JointNames(const Ros2ControllerNodeOptions& o) {
  if (o.ros.joint_names.empty()) {
    std::vector<std::string> names;
    for (const ControllerLaneOptions& lane : o.lanes) names.push_back(lane.lane);
    return names;
  }
  if (o.ros.joint_names.size() != o.lanes.size()) {
    throw core::ValidationError("ros.joint_names",
                                "ros.joint_names: " + std::to_string(o.ros.joint_names.size()) +
                                    " name(s) for " + std::to_string(o.lanes.size()) +
                                    " lane(s); give one robot joint per lane, in lane order");
  }
  return o.ros.joint_names;
}

std::vector<LaneController> MakeLanes(const Ros2ControllerNodeOptions& o) {
  std::vector<LaneController> lanes;
  for (const ControllerLaneOptions& lane : o.lanes) {
    const core::LaneSpec* spec = FindLane(o.scenario, lane.lane);
    const core::JointParams& joint = spec != nullptr ? spec->joint : o.scenario.joint;
    const core::TrajectoryParams& trajectory =
        spec != nullptr ? spec->trajectory : o.scenario.trajectory;
    lanes.emplace_back(core::MakeCompensator(lane.compensator), trajectory,
                       o.scenario.servo_period_s, o.scenario.Cycles(), joint.torque_limit_nm,
                       o.recovery);
  }
  return lanes;
}

// The lanes and the mapping, driven from the Fast DDS delivery thread; the
// mutex orders it against the main thread's final read.
class RosLoop {
 public:
  RosLoop(const Ros2ControllerNodeOptions& options, dds::Participant& participant,
          spdlog::logger& log)
      : options_(options),
        map_(JointNames(options)),
        group_(MakeLanes(options), options.scenario.SteadyStateFrom(), options.ros.effort),
        writer_(participant, options.ros.command_topic, {options.ros.writer_profile, {}}),
        log_(log) {
    command_.data(std::vector<double>(options.lanes.size(), 0.0));
  }
  ~RosLoop() { reader_.reset(); }
  RosLoop(const RosLoop&) = delete;
  RosLoop& operator=(const RosLoop&) = delete;

  void CreateReader(dds::Participant& participant) {
    dds::ReaderOptions ro;
    ro.profile = options_.ros.reader_profile;
    ro.mode = dds::ReceiveMode::kCallback;
    ro.on_sample = [this](const void* sample, std::uint64_t) {
      OnState(*static_cast<const sensor_msgs::msg::dds_::JointState_*>(sample));
    };
    reader_ = std::make_unique<dds::Reader<sensor_msgs::msg::dds_::JointState_PubSubType>>(
        participant, options_.ros.joint_states_topic, ro);
  }
  bool WaitForRobot(std::chrono::milliseconds timeout) {
    return reader_->WaitForWriters(1, timeout);
  }

  bool finished() const { return finished_.load(); }
  bool seen_state() const { return seen_state_.load(); }
  double quiet_s(std::int64_t now_ns) const {
    return static_cast<double>(now_ns - last_accepted_ns_.load()) * 1e-9;
  }
  // The main thread's check of the stream: logs the timeout once.
  void CheckStale(std::int64_t now_ns) {
    if (!seen_state_.load() || finished_.load()) return;
    const double quiet = quiet_s(now_ns);
    if (quiet > options_.ros.command_timeout_s && !stale_.exchange(true)) {
      std::lock_guard<std::mutex> lock(mutex_);
      ++counters_.stream_timeouts;
      log_.warn(
          "ros2: no accepted joint state on {} for {:.0f} ms (timeout {:.0f} ms): "
          "not publishing efforts until states return",
          options_.ros.joint_states_topic, quiet * 1e3, options_.ros.command_timeout_s * 1e3);
    }
  }

  Ros2ControllerRunSummary Finish() {
    stopped_.store(true);
    std::lock_guard<std::mutex> lock(mutex_);
    Ros2ControllerRunSummary s;
    s.ros = counters_;
    s.ros.map = map_.counters();
    const std::vector<LaneController>& lanes = group_.lanes();
    for (std::size_t i = 0; i < lanes.size(); ++i) {
      Ros2LaneSummary l;
      l.joint = map_.joint_names()[i];
      l.peak_error_rad = group_.peak_error_rad()[i];
      ControllerLaneSummary& c = l.lane;
      const LaneControllerCounters& lc = lanes[i].counters();
      c.lane = options_.lanes[i].lane;
      c.compensator = lanes[i].compensator().type();
      c.answered_states = lc.answered;
      c.skipped_states = lc.skipped;
      c.ignored_states = lc.ignored;
      c.clamped_commands = lc.clamped;
      c.held_states = lc.held;
      c.joint_restarts = lc.restarts;
      c.rejected_inputs = lanes[i].compensator().rejected_inputs();
      c.completed = finished_.load();
      s.lanes.push_back(l);
    }
    s.completed = finished_.load();
    return s;
  }

  void Drain() { writer_.entity().wait_for_acknowledgments(eprosima::fastrtps::Duration_t(1, 0)); }

 private:
  void OnState(const sensor_msgs::msg::dds_::JointState_& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (stopped_.load() || finished_.load()) return;
    ++counters_.states_received;
    const JointStateVerdict verdict =
        map_.Map(m.name(), m.position(), m.velocity(), m.effort(), StampNs(m.header().stamp()));
    if (verdict != JointStateVerdict::kAccepted) {
      if (map_.counters().rejected() <= kLoggedBadMessages) {
        const bool names_joint = verdict == JointStateVerdict::kMissingName ||
                                 verdict == JointStateVerdict::kDuplicateName ||
                                 verdict == JointStateVerdict::kNotFinite;
        log_.warn(
            "ros2: joint state rejected ({}{}{}; {} name(s), {} position(s), {} "
            "velocit(ies)), not answered{}",
            VerdictName(verdict), names_joint ? ": joint " : "",
            names_joint ? map_.offending_joint() : std::string(), m.name().size(),
            m.position().size(), m.velocity().size(),
            map_.counters().rejected() == kLoggedBadMessages ? " (further rejections: "
                                                               "counted, not logged)"
                                                             : "");
      }
      return;
    }
    if (map_.run_id() != run_id_) {
      run_id_ = map_.run_id();
      const builtin_interfaces::msg::dds_::Time_& t = m.header().stamp();
      log_.info("ros2: time origin (t = 0 of every lane's trajectory): header.stamp {} ns",
                StampNs(t));
      if (run_id_ > 1) {
        log_.warn(
            "ros2: the robot's clock went back (restart {}): time origin reset, every lane "
            "starts a new run",
            run_id_ - 1);
      }
    }
    const bool resumed = stale_.exchange(false);
    if (resumed)
      log_.warn("ros2: joint states are back at t = {:.3f} s: publishing", map_.time_s());
    const JointGroupAction action = group_.Answer(map_, resumed);
    if (action == JointGroupAction::kFinished) finished_.store(true);
    if (action == JointGroupAction::kIgnored) ++counters_.ignored_by_lanes;
    last_accepted_ns_.store(dds::SteadyClockNs());
    seen_state_.store(true);
    if (action == JointGroupAction::kPublish) {
      std::copy(group_.efforts_nm().begin(), group_.efforts_nm().end(), command_.data().begin());
      if (writer_.Write(command_)) ++counters_.commands_published;
    }
  }

  const Ros2ControllerNodeOptions& options_;
  JointStateMap map_;
  JointGroupController group_;
  dds::Writer<std_msgs::msg::dds_::Float64MultiArray_PubSubType> writer_;
  std::unique_ptr<dds::Reader<sensor_msgs::msg::dds_::JointState_PubSubType>> reader_;
  spdlog::logger& log_;
  std::mutex mutex_;
  std_msgs::msg::dds_::Float64MultiArray_ command_;
  RosControlCounters counters_;
  std::uint64_t run_id_{0};  // JointStateMap::run_id() of the last accepted state
  std::atomic<bool> stopped_{false};
  std::atomic<bool> finished_{false};
  std::atomic<bool> seen_state_{false};
  std::atomic<bool> stale_{false};
  std::atomic<std::int64_t> last_accepted_ns_{dds::SteadyClockNs()};
};

}  // namespace

Ros2ControllerRunSummary RunRos2ControllerNode(const Ros2ControllerNodeOptions& options,
                                               dds::ShutdownSignal& shutdown,
                                               std::shared_ptr<spdlog::logger> log) {
  options.scenario.Validate();
  if (options.lanes.empty())
    throw core::ConfigError("a controller process needs at least one lane");
  if (!(options.ros.command_timeout_s > 0.0)) {
    throw core::ValidationError("ros.command_timeout_s", "ros.command_timeout_s must be > 0");
  }
  if (options.ros.joint_states_topic.empty()) {
    throw core::ValidationError("ros.joint_states_topic",
                                "ros.joint_states_topic must not be empty");
  }
  if (options.ros.command_topic.empty()) {
    throw core::ValidationError("ros.command_topic", "ros.command_topic must not be empty");
  }
  dds::Participant participant({options.domain_id, options.ros.participant_profile, "", 0}, log);
  RosLoop loop(options, participant, *log);
  loop.CreateReader(participant);
  std::string joints;
  for (std::size_t i = 0; i < options.lanes.size(); ++i) {
    joints += (i == 0 ? "" : ", ") + options.lanes[i].lane + "→" + JointNames(options)[i];
  }
  log->info("ros2: controller up on domain {}: joint states from {}, efforts to {} (lanes {})",
            options.domain_id, options.ros.joint_states_topic, options.ros.command_topic, joints);
  const std::chrono::milliseconds startup_timeout(
      static_cast<std::int64_t>(options.startup_timeout_s * 1e3));
  if (!loop.WaitForRobot(startup_timeout)) {
    throw dds::DdsError("ros2: no joint state writer on " + options.ros.joint_states_topic +
                        " matched within " + std::to_string(options.startup_timeout_s) + " s");
  }
  Ros2ControllerRunSummary summary;
  while (!shutdown.requested()) {
    shutdown.WaitFor(std::chrono::milliseconds(10), std::chrono::milliseconds(5));
    if (loop.finished()) break;
    const std::int64_t now_ns = dds::SteadyClockNs();
    loop.CheckStale(now_ns);
    const double quiet = loop.quiet_s(now_ns);
    if (!loop.seen_state()) {
      if (quiet > std::max(options.idle_exit_s, options.startup_timeout_s)) {
        summary.stop_reason = "no joint state";
        break;
      }
    } else if (options.idle_exit_s > 0.0 && quiet > options.idle_exit_s) {
      summary.stop_reason = "joint states silent";
      break;
    }
  }
  const std::string reason = summary.stop_reason;
  summary = loop.Finish();
  summary.stop_reason =
      !reason.empty() ? reason : (summary.completed ? "scenario finished" : "shutdown requested");
  loop.Drain();
  const RosControlCounters& c = summary.ros;
  for (const Ros2LaneSummary& l : summary.lanes) {
    log->info(
        "lane {} (joint {}): controller stopped ({}): answered {}, rejected inputs {}, "
        "limited to the torque limit {}, peak error {:.3e} rad",
        l.lane.lane, l.joint, summary.stop_reason, l.lane.answered_states, l.lane.rejected_inputs,
        l.lane.clamped_commands, l.peak_error_rad);
  }
  log->info(
      "ros2: states received {}, accepted {}, rejected {} (missing name {}, named twice {}, "
      "lengths {}, non-finite {}, stamp {}), name orders {}, robot restarts {}, commands "
      "published {}, stream timeouts {}",
      c.states_received, c.map.accepted, c.map.rejected(), c.map.missing_name, c.map.duplicate_name,
      c.map.length_mismatch, c.map.not_finite, c.map.stamp_not_increasing, c.map.remaps,
      c.map.restarts, c.commands_published, c.stream_timeouts);
  return summary;
}

}  // namespace stiction::controller
