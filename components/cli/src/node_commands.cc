// `stiction joint`, `stiction control` and `stiction record`: each wires one
// node library to the command line, the scenario file and the QoS profiles.

#include <sched.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>

#include "stiction/cli/field_flags.h"
#include "stiction/cli/fit_dir.h"
#include "stiction/cli/node_options.h"
#include "stiction/cli/process_group.h"
#include "stiction/cli/report.h"
#include "stiction/cli/subcommand.h"
#include "stiction/config/compensator_registry.h"
#include "stiction/config/config_files.h"
#include "stiction/controller/controller_node.h"
#include "stiction/controller/ros2_controller_node.h"
#include "stiction/core/errors.h"
#include "stiction/dds/error.h"
#include "stiction/dds/qos_profiles.h"
#include "stiction/dds/realtime_memory.h"
#include "stiction/dds/wire_csv.h"
#include "stiction/joint/joint_node.h"
#include "stiction/recorder/recorder_node.h"

namespace stiction::cli {

std::string DefaultConfigDir() {
  // An installed binary (PREFIX/bin/stiction) reads PREFIX/share/stiction/config;
  // the one in the build tree, the source tree's config/.
  const std::filesystem::path installed =
      std::filesystem::path(SelfExecutable()).parent_path().parent_path() /
      STICTION_INSTALL_CONFIG_DIR;
  std::error_code ec;
  if (std::filesystem::is_directory(installed, ec)) return installed.string();
  return STICTION_DEFAULT_CONFIG_DIR;
}

void AddNodeOptions(CLI::App& cmd, NodeCliOptions& o, const std::string& default_qos,
                    const std::string& default_profile) {
  o.qos_file = default_qos;
  o.profile = default_profile;
  cmd.add_option("--config", o.config_file, "scenario YAML file (joint, trajectory, lanes)")
      ->required()
      ->check(CLI::ExistingFile);
  AddFitDirOption(cmd, o.fit_dir);
  cmd.add_option("--qos", o.qos_file, "Fast DDS XML profile file")->capture_default_str();
  cmd.add_option("--profile", o.profile,
                 "profile NAME: selects NAME_participant, NAME_writer, NAME_reader")
      ->capture_default_str();
  cmd.add_option("--domain", o.domain_id, "DDS domain id (0..232)")
      ->check(CLI::Range(0, 232))
      ->capture_default_str();
  auto* lane = cmd.add_option("--lane", o.lane, "comparison lane (a lane name of the scenario)");
  cmd.add_option("--lanes", o.lanes,
                 "several lanes in one process: a,b,c (lane names of the scenario) or all")
      ->excludes(lane);
  cmd.add_option("--topic-suffix", o.topic_suffix, "appended to every topic name (tests)");
  cmd.add_option("--drop-data-percent", o.drop_data_percent,
                 "fault injection: Fast DDS test UDP transport dropping this % of DATA messages "
                 "(use with --qos config/qos/udp_only.xml --profile udp_only)")
      ->check(CLI::Range(0, 100));
  cmd.add_option("--duration-scale", o.duration_scale,
                 "run the scenario with its duration and event times scaled by this factor "
                 "(what `compare --suite --short` passes its DDS nodes)")
      ->check(CLI::PositiveNumber);
}

// --rt-priority: SCHED_FIFO for this thread before any DDS entity exists, so
// the Fast DDS threads created afterwards inherit it (the delivery thread that
// answers states runs the controller). Needs root or CAP_SYS_NICE.
void ApplyRealtimePriority(int priority, spdlog::logger& log) {
  if (priority <= 0) return;
  sched_param param{};
  param.sched_priority = priority;
  if (sched_setscheduler(0, SCHED_FIFO, &param) != 0) {
    throw std::runtime_error("--rt-priority " + std::to_string(priority) +
                             ": cannot set SCHED_FIFO (" + std::strerror(errno) +
                             "; needs root or CAP_SYS_NICE)");
  }
  log.info("running with SCHED_FIFO priority {}", priority);
}

// --cpu: every thread of the node on CPU `cpu`, set before any DDS entity
// exists, so the Fast DDS threads created afterwards inherit it. -1: wherever
// the kernel puts them.
void ApplyCpu(int cpu, spdlog::logger& log) {
  if (cpu < 0) return;
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(cpu, &set);
  if (sched_setaffinity(0, sizeof(set), &set) != 0) {
    throw core::ConfigError("--cpu " + std::to_string(cpu) + ": cannot run on that CPU (" +
                            std::strerror(errno) + ")");
  }
  log.info("running on CPU {}", cpu);
}

namespace {

// The fields of joint::JointNodeOptions that `stiction joint` sets by flag.
constexpr FieldFlag kJointFlags[] = {
    {"mode", "--mode"},
    {"interface", "--interface"},
    {"lanes", "--lanes"},
    {"ros.rate_hz", "--ros-rate-hz"},
    {"ros.joint_names", "--ros-joint-names"},
    {"ros.topic", "--ros-topic"},
    {"ros_robot.command_topic", "--ros-command-topic"},
};

// The fields of controller::Ros2ControllerNodeOptions (and of the
// JointStateMap it builds from them) that `stiction control` sets by flag.
constexpr FieldFlag kRos2ControlFlags[] = {
    {"ros.joint_names", "--ros-joint-names"},
    {"joint_names", "--ros-joint-names"},
    {"ros.command_timeout_s", "--command-timeout-ms"},
    {"ros.joint_states_topic", "--ros-joint-states-topic"},
    {"ros.command_topic", "--ros-command-topic"},
};

// A bad QoS file or profile name is bad configuration: exit 2, like YAML.
dds::NodeQos LoadQosOrConfigError(const NodeCliOptions& node, bool writer, bool reader) {
  try {
    return dds::LoadNodeQos(node.qos_file, node.profile, writer, reader);
  } catch (const dds::DdsError& e) {
    throw core::ConfigError(e.what());
  }
}

// The ROS 2 mirror's options with its writer profile (--ros-qos FILE
// --ros-profile NAME: NAME_writer) loaded, when the mirror is on. A bad rate,
// file or name is bad configuration too.
joint::RosMirrorOptions WithMirrorQos(joint::RosMirrorOptions ros,
                                      const core::ScenarioParams& scenario, const std::string& file,
                                      const std::string& profile) {
  const std::uint64_t decimation = WithFlagNames(kJointFlags, [&] {
    return joint::RosMirrorDecimation(scenario.servo_period_s, ros.rate_hz);
  });
  if (decimation == 0) return ros;
  if (ros.topic.empty()) throw core::ConfigError("--ros-topic must not be empty");
  try {
    dds::LoadQosProfiles(file);
    ros.writer_profile = profile + "_writer";
    dds::RequireQosProfile(dds::ProfileKind::kDataWriter, ros.writer_profile, file);
  } catch (const dds::DdsError& e) {
    throw core::ConfigError(e.what());
  }
  return ros;
}

const core::LaneSpec* FindLane(const core::ScenarioParams& s, const std::string& name) {
  for (const core::LaneSpec& lane : s.lanes) {
    if (lane.name == name) return &lane;
  }
  return nullptr;
}

// --duration on a node: the steady-state window only matters for reports, so
// a shorter run moves its start to 0 rather than failing validation.
void OverrideDuration(core::ScenarioParams& s, double duration_s) {
  if (duration_s <= 0.0) return;
  s.duration_s = duration_s;
  if (s.SteadyStateFrom() >= duration_s) s.steady_state_from_s = 0.0;
}

std::string LaneNames(const core::ScenarioParams& s) {
  std::string names;
  for (const core::LaneSpec& lane : s.lanes) names += (names.empty() ? "" : ", ") + lane.name;
  return names;
}

// The lanes of a node: --lane NAME, --lanes a,b,c or --lanes all; none
// given: every lane when `all_by_default` (the recorder), else an error. Every
// name must be a lane of the scenario (a typo would start a node that no peer
// ever meets), once.
std::vector<std::string> NodeLanes(const core::ScenarioParams& s, const NodeCliOptions& node,
                                   bool all_by_default) {
  std::vector<std::string> names;
  if (!node.lane.empty()) {
    names = {node.lane};
  } else if (node.lanes == "all" || (node.lanes.empty() && all_by_default)) {
    for (const core::LaneSpec& lane : s.lanes) names.push_back(lane.name);
  } else if (node.lanes.empty()) {
    throw core::ConfigError("give --lane NAME or --lanes a,b,c|all (lanes of " + node.config_file +
                            ": " + LaneNames(s) + ")");
  } else {
    std::size_t from = 0;
    while (from <= node.lanes.size()) {
      const std::size_t comma = std::min(node.lanes.find(',', from), node.lanes.size());
      names.push_back(node.lanes.substr(from, comma - from));
      from = comma + 1;
    }
  }
  const char* option = node.lane.empty() ? "--lanes " : "--lane ";
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (FindLane(s, names[i]) == nullptr) {
      throw core::ConfigError(option + (names[i].empty() ? std::string("''") : names[i]) +
                              " is not a lane of " + node.config_file + " (" + LaneNames(s) + ")");
    }
    if (std::find(names.begin(), names.begin() + static_cast<std::ptrdiff_t>(i), names[i]) !=
        names.begin() + static_cast<std::ptrdiff_t>(i)) {
      throw core::ConfigError(option + node.lanes + ": lane " + names[i] + " is named twice");
    }
  }
  if (names.empty()) throw core::ConfigError(std::string(option) + ": no lane named");
  return names;
}

// --inject-stall-ms / --inject-stall-at-s (both nodes).
struct StallCliOptions {
  double stall_ms{0.0};
  double at_s{0.0};
  dds::StallInjection ToInjection() const { return {stall_ms * 1e-3, at_s}; }
};

void AddStallOptions(CLI::App& cmd, StallCliOptions& o) {
  cmd.add_option("--inject-stall-ms", o.stall_ms,
                 "fault injection: the loop thread sleeps this long once (a stalled machine)")
      ->check(CLI::Range(0.0, 60000.0));
  cmd.add_option("--inject-stall-at-s", o.at_s,
                 "... at the first cycle at or after this simulated time [s]")
      ->check(CLI::NonNegativeNumber);
}

// --mlock / --stack-prefault-kib (joint and controller). Both off unless
// asked for: in the interleaved A/B of README "Benchmark the DDS loop"
// ("Memory locked, stack pre-faulted") neither changed the late wake-ups of a
// real-time run nor the lockstep round trip on a host without swap (the loop
// took about 20 minor page faults in 20 s without them), and mlockall costs
// about 115 MiB of RSS per process. For hosts that swap or reclaim pages.
struct MemoryCliOptions {
  std::string mlock{"off"};
  int stack_prefault_kib{0};
  dds::RealtimeMemoryOptions Resolve() const {
    dds::RealtimeMemoryOptions m;
    m.lock = dds::ParseMemoryLock(mlock);
    m.stack_prefault_bytes = static_cast<std::size_t>(stack_prefault_kib) * 1024;
    return m;
  }
};

void AddMemoryOptions(CLI::App& cmd, MemoryCliOptions& o) {
  cmd.add_option("--mlock", o.mlock,
                 "mlockall(MCL_CURRENT|MCL_FUTURE): off | start (before any DDS entity) | loop "
                 "(after the endpoints matched, before the first cycle); about 115 MiB more RSS; "
                 "a failure (no CAP_IPC_LOCK, ulimit -l) is a warning")
      ->check(CLI::IsMember({"off", "start", "loop"}))
      ->capture_default_str();
  cmd.add_option("--stack-prefault-kib", o.stack_prefault_kib,
                 "stack touched on the loop thread before the first cycle [KiB]")
      ->check(CLI::Range(0, 65536))
      ->capture_default_str();
}

// The memory lock that comes before any DDS entity (--mlock start); the
// nodes do the rest (dds::PrepareLoopMemory).
void ApplyStartMemory(const dds::RealtimeMemoryOptions& m, spdlog::logger& log) {
  if (m.lock == dds::MemoryLock::kAtStart) dds::LockProcessMemory(log);
}

// The scenario of a node. A lane whose fitted friction file is missing is left
// out, unless it is the node's own lane and `own_lane_needs_it` (then its
// error is thrown): a joint or controller of another lane, or a recorder,
// does not need that fit.
core::ScenarioParams LoadNodeScenario(const NodeCliOptions& node, bool own_lane_needs_it,
                                      spdlog::logger& log) {
  std::vector<config::LeftOutLane> left_out;
  core::ScenarioParams scenario =
      config::LoadScenarioFile(node.config_file, ConfigOptionsFor(node.fit_dir), &left_out);
  const std::string listed = "," + node.lanes + ",";
  for (const config::LeftOutLane& lane : left_out) {
    const bool own =
        lane.lane == node.lane || listed.find("," + lane.lane + ",") != std::string::npos;
    if (own && own_lane_needs_it) throw lane.error;
    log.warn("lane '{}' left out: {}", lane.lane, lane.error.what());
  }
  core::ScaleTimes(scenario, node.duration_scale);
  try {
    scenario.Validate();
  } catch (const core::ValidationError& e) {
    throw core::ConfigError(node.config_file + ": with --duration-scale " +
                            std::to_string(node.duration_scale) + ": " + e.what());
  }
  return scenario;
}

nlohmann::json RosCommandsJson(const joint::RosCommandCounters& r) {
  return {{"received", r.received},        {"accepted", r.accepted},     {"rejected", r.rejected()},
          {"wrong_size", r.wrong_size},    {"not_finite", r.not_finite}, {"too_old", r.too_old},
          {"before_state", r.before_state}};
}

nlohmann::json LaneCountersJson(const joint::JointLaneCounters& c) {
  return {{"cycles", c.cycles},
          {"applied_commands", c.applied_commands},
          {"late_commands", c.late_commands},
          {"missing_commands", c.missing_commands},
          {"rejected_commands", c.rejected_commands},
          {"duplicate_commands", c.duplicate_commands},
          {"safe_state_entries", c.safe_state_entries}};
}

// The process's summary: the counters of every lane summed at the top (one
// lane: that lane's), the timing of the one loop, and `lanes`, each lane's own.
void WriteJointStats(const std::string& path, const joint::JointNodeOptions& o,
                     const joint::JointRunSummary& s) {
  nlohmann::json stats = LaneCountersJson(s.Total());
  stats.update(
      {{"lane", o.lanes.size() == 1 ? o.lanes.front() : std::string()},
       {"mode", joint::TimingModeName(o.mode)},
       {"completed", s.completed},
       {"stop_reason", s.stop_reason},
       {"late_cycles", s.late_cycles},
       {"max_wakeup_lateness_us", s.max_wakeup_lateness_us},
       {"max_write_us", s.max_write_us},
       {"schedule_resyncs", s.schedule_resyncs},
       {"skipped_periods", s.skipped_periods},
       {"stepped_down", s.stepped_down},
       {"overloaded", s.overloaded},
       {"round_trip_median_us", s.round_trip_median_us},
       {"round_trip_p99_us", s.round_trip_p99_us},
       {"round_trip_max_us", s.round_trip_max_us},
       {"loop_wall_s", s.loop_wall_s},
       {"drop_data_percent", o.drop_data_percent},
       {"transport_data_messages", s.transport_data_messages},
       {"transport_dropped_messages", s.transport_dropped_messages},
       {"mlock", dds::MemoryLockName(o.memory.lock)},
       {"stack_prefault_bytes", o.memory.stack_prefault_bytes},
       {"loop_minor_faults", s.memory_in_loop.minor_faults},
       {"loop_major_faults", s.memory_in_loop.major_faults},
       {"rss_mib", s.memory_in_loop.rss_mib},
       {"peak_rss_mib", s.memory_in_loop.peak_rss_mib},
       {"locked_mib", s.memory_in_loop.locked_mib},
       {"rate_hz",
        s.loop_wall_s > 0.0 ? static_cast<double>(s.Total().cycles) / s.loop_wall_s : 0.0}});
  nlohmann::json lanes = nlohmann::json::array();
  for (const joint::JointLaneSummary& lane : s.lanes) {
    nlohmann::json entry = LaneCountersJson(lane.counters);
    entry["lane"] = lane.lane;
    entry["round_trip_median_us"] = lane.round_trip_median_us;
    entry["round_trip_p99_us"] = lane.round_trip_p99_us;
    lanes.push_back(entry);
  }
  stats["lanes"] = lanes;
  stats["interface"] = o.interface == joint::JointInterface::kRos2 ? "ros2" : "stiction";
  if (o.interface == joint::JointInterface::kRos2) {
    stats["ros_commands"] = RosCommandsJson(s.ros_commands);
  }
  WriteFileAtomically(path, stats.dump(2) + "\n");
}

// `stiction joint --interface ros2`: real time unless --mode says otherwise
// (then RunJointNode refuses it), joint states at the servo rate unless
// --ros-rate-hz, the robot-side QoS (ros2_robot.xml) unless --ros-qos /
// --ros-profile; no --topic-suffix (the robot's topics are named by
// --ros-topic and --ros-command-topic).
template <typename State>
void ApplyRos2JointDefaults(State& st, const core::ScenarioParams& scenario) {
  if (st.mode_option->count() == 0) st.mode = "realtime";
  if (st.ros_rate_option->count() == 0) st.ros.rate_hz = 1.0 / scenario.servo_period_s;
  if (st.ros.rate_hz == 0.0) {
    throw core::ConfigError(
        "--ros-rate-hz 0: with --interface ros2 the joint states are the interface; give a rate "
        "> 0");
  }
  if (st.ros_qos_option->count() == 0) st.ros_qos_file = DefaultConfigDir() + "/qos/ros2_robot.xml";
  if (st.ros_profile_option->count() == 0) st.ros_profile = "ros2_robot";
  if (!st.node.topic_suffix.empty()) {
    throw core::ConfigError(
        "--topic-suffix does not apply to --interface ros2 (the robot's topics are named by "
        "--ros-topic and --ros-command-topic)");
  }
  if (st.mode == "lockstep") {
    throw core::ConfigError(
        "--interface ros2 runs in real time only (--mode realtime): ROS 2 effort commands carry "
        "no sequence number for a lockstep joint to wait for");
  }
}

// The effort command reader's profile NAME_reader of --ros-qos FILE (already
// loaded by WithMirrorQos).
std::string RequireRosReaderProfile(const std::string& file, const std::string& profile) {
  try {
    dds::RequireQosProfile(dds::ProfileKind::kDataReader, profile + "_reader", file);
  } catch (const dds::DdsError& e) {
    throw core::ConfigError(e.what());
  }
  return profile + "_reader";
}

}  // namespace

void AddJointCommand(CLI::App& app, SubcommandList& list) {
  struct State {
    NodeCliOptions node;
    std::string mode{"lockstep"};
    double duration_s{0.0};
    double command_timeout_ms{20.0};
    int rearm_after{10};
    int state_readers{1};
    double drain_timeout_s{2.0};
    double startup_timeout_s{30.0};
    std::string record_dir;
    std::string timing_dir;
    std::string stats_file;
    int rt_priority{0};
    int cpu{-1};
    joint::RosMirrorOptions ros;
    std::string ros_qos_file;
    std::string ros_profile{"ros2_mirror"};
    StallCliOptions stall;
    MemoryCliOptions memory;
    std::string interface { "stiction" };
    joint::RosRobotOptions ros_robot;
    // Given on the command line (--interface ros2 changes their defaults).
    CLI::Option* mode_option{nullptr};
    CLI::Option* ros_rate_option{nullptr};
    CLI::Option* ros_qos_option{nullptr};
    CLI::Option* ros_profile_option{nullptr};
  };
  auto st = std::make_shared<State>();
  st->ros_qos_file = DefaultConfigDir() + "/qos/ros2_mirror.xml";
  CLI::App* cmd = app.add_subcommand(
      "joint",
      "Run the simulated joints of scenario lanes as one DDS participant (one loop ticks\n"
      "every lane).\n"
      "Examples:\n"
      "  stiction joint --config config/scenarios/paper.yaml --lane pd --mode realtime\n"
      "  stiction joint --config config/scenarios/paper.yaml --lanes all --mode realtime");
  cmd->footer(
      "ROS 2 mirror: the joint also publishes sensor_msgs/msg/JointState on rt/joint_states\n"
      "(not suffixed by --topic-suffix) every round(servo rate / --ros-rate-hz) cycles, one\n"
      "message with every lane of the process (as joint_state_broadcaster does): name[i] =\n"
      "--ros-joint-names' i-th name (default: the lane), position = measured (encoder)\n"
      "position [rad], velocity [rad/s], effort = applied torque [N·m]. header.stamp:\n"
      "simulated time in lockstep, the system clock (the scheduled tick) in realtime.\n"
      "Example (ROS 2 tools see joints 'shoulder' and 'elbow'):\n"
      "  stiction joint --config config/scenarios/paper.yaml --lanes pd,srwnn \\\n"
      "    --ros-joint-names shoulder,elbow\n"
      "--interface ros2: the joints act as a ros2_control robot instead of speaking stiction's\n"
      "topics: that JointState at the servo rate (or --ros-rate-hz) is the state, and efforts\n"
      "come from --ros-command-topic (std_msgs/msg/Float64MultiArray, one per lane in lane\n"
      "order, as effort_controllers/JointGroupEffortController). Real time only; QoS from\n"
      "config/qos/ros2_robot.xml. Example:\n"
      "  stiction joint --interface ros2 --config config/scenarios/paper.yaml --lane pd");
  AddNodeOptions(*cmd, st->node, DefaultConfigDir() + "/qos/control_loop.xml", "control_loop");
  st->mode_option = cmd->add_option("--mode", st->mode,
                                    "lockstep | realtime (--interface ros2: realtime only, "
                                    "the default there)")
                        ->check(CLI::IsMember({"lockstep", "realtime"}))
                        ->capture_default_str();
  cmd->add_option("--interface", st->interface,
                  "stiction (its own topics) | ros2 (a ros2_control robot: sensor_msgs/JointState "
                  "out, std_msgs/Float64MultiArray efforts in)")
      ->check(CLI::IsMember({"stiction", "ros2"}))
      ->capture_default_str();
  cmd->add_option("--ros-command-topic", st->ros_robot.command_topic,
                  "ros2: the effort controller's Float64MultiArray topic (DDS name)")
      ->capture_default_str();
  cmd->add_option("--duration", st->duration_s, "simulated seconds (default: the scenario's)")
      ->check(PositiveNumber());
  cmd->add_option("--command-timeout-ms", st->command_timeout_ms,
                  "real-time: safe state after this long without a valid command (ros2: also "
                  "rejects a command whose source timestamp is older)")
      ->check(PositiveNumber())
      ->capture_default_str();
  cmd->add_option("--rearm-after", st->rearm_after,
                  "real-time: consecutive fresh commands that re-arm the joint")
      ->check(PositiveNumber())
      ->capture_default_str();
  cmd->add_option("--drain-timeout", st->drain_timeout_s,
                  "at the end, wait up to this long for readers to acknowledge every state [s]")
      ->check(PositiveNumber())
      ->capture_default_str();
  cmd->add_option("--state-readers", st->state_readers,
                  "start when this many state readers matched (controller + recorder)")
      ->check(PositiveNumber())
      ->capture_default_str();
  cmd->add_option("--startup-timeout", st->startup_timeout_s, "discovery bound [s]")
      ->check(PositiveNumber())
      ->capture_default_str();
  cmd->add_option("--record", st->record_dir,
                  "write every published state to DIR/<lane>.joint_state.csv at the end");
  cmd->add_option("--timing", st->timing_dir,
                  "lockstep: stamp every cycle (state write, command receipt, plant step) and "
                  "write DIR/<lane>.joint_timing.csv at the end");
  cmd->add_option("--stats", st->stats_file, "write the run summary as JSON to FILE");
  cmd->add_option("--cpu", st->cpu,
                  "run every thread of the node on this CPU (set before any DDS entity exists)")
      ->check(CLI::Range(0, 1023));
  cmd->add_option("--rt-priority", st->rt_priority,
                  "SCHED_FIFO priority for the node's threads (1..99; needs root)")
      ->check(CLI::Range(0, 99));
  st->ros_rate_option =
      cmd->add_option("--ros-rate-hz", st->ros.rate_hz,
                      "ROS 2 mirror rate [Hz]: every round(servo rate / rate) cycles; 0 turns it "
                      "off (--interface ros2: default the servo rate, must be > 0)")
          ->capture_default_str();
  cmd->add_option("--ros-topic", st->ros.topic,
                  "ROS 2 mirror topic (DDS name; ROS 2 adds the rt/ prefix to /joint_states)")
      ->capture_default_str();
  // One spelling with `stiction control --ros-joint-names`; the singular of
  // earlier releases is kept as an alias.
  cmd->add_option("--ros-joint-names,--ros-joint-name", st->ros.joint_names,
                  "JointState.name of each lane, a,b,c in lane order (default: the lane names)")
      ->delimiter(',');
  cmd->add_option("--ros-frame-id", st->ros.frame_id,
                  "JointState header.frame_id (default: empty)");
  cmd->add_option("--ros-readers", st->ros.readers,
                  "start when this many readers of the mirror matched too (default 0)")
      ->check(CLI::NonNegativeNumber);
  st->ros_qos_option =
      cmd->add_option("--ros-qos", st->ros_qos_file,
                      "Fast DDS XML file with the mirror's profile (--interface ros2: default "
                      "qos/ros2_robot.xml)")
          ->capture_default_str();
  st->ros_profile_option =
      cmd->add_option("--ros-profile", st->ros_profile,
                      "mirror profile NAME: selects the data writer profile NAME_writer "
                      "(--interface ros2: default ros2_robot, and NAME_reader for the efforts)")
          ->capture_default_str();
  AddStallOptions(*cmd, st->stall);
  AddMemoryOptions(*cmd, st->memory);

  list.push_back(
      {cmd, [st](spdlog::logger& log) {
         joint::JointNodeOptions o;
         o.record_dir = st->record_dir;
         RequireWritableDirectory(o.record_dir, "--record");
         o.timing_dir = st->timing_dir;
         RequireWritableDirectory(o.timing_dir, "--timing");
         o.scenario = LoadNodeScenario(st->node, true, log);
         OverrideDuration(o.scenario, st->duration_s);
         o.lanes = NodeLanes(o.scenario, st->node, false);
         o.topic_suffix = st->node.topic_suffix;
         o.domain_id = st->node.domain_id;
         o.drop_data_percent = static_cast<std::uint8_t>(st->node.drop_data_percent);
         const bool ros2 = st->interface == "ros2";
         if (ros2) ApplyRos2JointDefaults(*st, o.scenario);
         o.mode =
             st->mode == "lockstep" ? joint::TimingMode::kLockstep : joint::TimingMode::kRealtime;
         o.safety.command_timeout_s = st->command_timeout_ms * 1e-3;
         o.safety.rearm_after_commands = st->rearm_after;
         o.state_readers = st->state_readers;
         o.drain_timeout_s = st->drain_timeout_s;
         o.startup_timeout_s = st->startup_timeout_s;
         o.qos = LoadQosOrConfigError(st->node, true, true);
         o.ros = WithMirrorQos(st->ros, o.scenario, st->ros_qos_file, st->ros_profile);
         if (ros2) {
           o.interface = joint::JointInterface::kRos2;
           o.ros_robot = st->ros_robot;
           o.ros_robot.reader_profile = RequireRosReaderProfile(st->ros_qos_file, st->ros_profile);
         }
         o.inject_stall = st->stall.ToInjection();
         o.memory = st->memory.Resolve();
         ApplyCpu(st->cpu, log);
         ApplyRealtimePriority(st->rt_priority, log);
         ApplyStartMemory(o.memory, log);
         dds::ShutdownSignal shutdown;
         const joint::JointRunSummary s = WithFlagNames(kJointFlags, [&] {
           return joint::RunJointNode(o, shutdown,
                                      std::shared_ptr<spdlog::logger>(&log, [](auto*) {}));
         });
         for (const joint::JointLaneSummary& lane : s.lanes) {
           const joint::JointLaneCounters& c = lane.counters;
           std::printf(
               "joint %s: %s; cycles %llu, applied %llu, late %llu, missing %llu, "
               "rejected %llu, late wake-ups %llu (max %.0f us), safe-state entries "
               "%llu\n",
               lane.lane.c_str(), s.stop_reason.c_str(), static_cast<unsigned long long>(c.cycles),
               static_cast<unsigned long long>(c.applied_commands),
               static_cast<unsigned long long>(c.late_commands),
               static_cast<unsigned long long>(c.missing_commands),
               static_cast<unsigned long long>(c.rejected_commands),
               static_cast<unsigned long long>(s.late_cycles), s.max_wakeup_lateness_us,
               static_cast<unsigned long long>(c.safe_state_entries));
         }
         std::printf("joint: %s\n", dds::Describe(s.memory_in_loop).c_str());
         if (ros2) {
           const joint::RosCommandCounters& r = s.ros_commands;
           std::printf(
               "ros2: effort commands received %llu, accepted %llu, rejected %llu "
               "(wrong size %llu, not finite %llu, too old %llu), applied before "
               "their state %llu\n",
               static_cast<unsigned long long>(r.received),
               static_cast<unsigned long long>(r.accepted),
               static_cast<unsigned long long>(r.rejected()),
               static_cast<unsigned long long>(r.wrong_size),
               static_cast<unsigned long long>(r.not_finite),
               static_cast<unsigned long long>(r.too_old),
               static_cast<unsigned long long>(r.before_state));
         }
         std::fflush(stdout);
         if (!st->stats_file.empty()) WriteJointStats(st->stats_file, o, s);
         if (s.overloaded) {
           log.error(
               "joint: stopped by overload: this machine could not keep "
               "the servo period for {} lane(s) (see the OVERLOAD lines above)",
               o.lanes.size());
         }
         // Stopped by a signal is a clean exit; a lost lockstep peer is not.
         if (s.completed || shutdown.requested()) return kExitOk;
         return kExitRuntime;
       }});
}

// `stiction control --interface ros2`: the lanes of `o` against a
// ros2_control robot. Prints what the native controller prints per lane, plus
// the peak error and the ROS counters.
template <typename State>
int RunRos2Control(const State& st, const controller::ControllerNodeOptions& native,
                   spdlog::logger& log) {
  controller::Ros2ControllerNodeOptions o;
  o.scenario = native.scenario;
  o.lanes = native.lanes;
  o.recovery = native.recovery;
  o.domain_id = st.node.domain_id;
  o.startup_timeout_s = st.startup_timeout_s;
  o.idle_exit_s = st.idle_exit_s;
  o.ros = st.ros;
  o.ros.command_timeout_s = st.command_timeout_ms * 1e-3;
  o.ros.effort = st.ros_effort == "applied" ? controller::EffortFeedback::kApplied
                                            : controller::EffortFeedback::kMeasured;
  if (!st.ros_joint_names.empty()) {
    o.ros.joint_names.clear();
    std::size_t from = 0;
    while (from <= st.ros_joint_names.size()) {
      const std::size_t comma =
          std::min(st.ros_joint_names.find(',', from), st.ros_joint_names.size());
      o.ros.joint_names.push_back(st.ros_joint_names.substr(from, comma - from));
      from = comma + 1;
    }
  }
  if (!st.node.topic_suffix.empty()) {
    throw core::ConfigError(
        "--topic-suffix does not apply to --interface ros2 (the robot's topics are named by "
        "--ros-joint-states-topic and --ros-command-topic)");
  }
  try {
    dds::LoadQosProfiles(st.node.qos_file);
    o.ros.participant_profile = st.node.profile + "_participant";
    dds::RequireQosProfile(dds::ProfileKind::kParticipant, o.ros.participant_profile,
                           st.node.qos_file);
    dds::LoadQosProfiles(st.ros_qos_file);
    o.ros.reader_profile = st.ros_profile + "_reader";
    o.ros.writer_profile = st.ros_profile + "_writer";
    dds::RequireQosProfile(dds::ProfileKind::kDataReader, o.ros.reader_profile, st.ros_qos_file);
    dds::RequireQosProfile(dds::ProfileKind::kDataWriter, o.ros.writer_profile, st.ros_qos_file);
  } catch (const dds::DdsError& e) {
    throw core::ConfigError(e.what());
  }
  ApplyRealtimePriority(st.rt_priority, log);
  dds::ShutdownSignal shutdown;
  const controller::Ros2ControllerRunSummary s = WithFlagNames(kRos2ControlFlags, [&] {
    return controller::RunRos2ControllerNode(o, shutdown,
                                             std::shared_ptr<spdlog::logger>(&log, [](auto*) {}));
  });
  for (const controller::Ros2LaneSummary& l : s.lanes) {
    std::printf(
        "control %s (%s): %s; answered %llu, skipped %llu, rejected inputs %llu, limited %llu, "
        "restarts %llu; joint %s, peak error %.4e rad\n",
        l.lane.lane.c_str(), l.lane.compensator.c_str(), s.stop_reason.c_str(),
        static_cast<unsigned long long>(l.lane.answered_states),
        static_cast<unsigned long long>(l.lane.skipped_states),
        static_cast<unsigned long long>(l.lane.rejected_inputs),
        static_cast<unsigned long long>(l.lane.clamped_commands),
        static_cast<unsigned long long>(l.lane.joint_restarts), l.joint.c_str(), l.peak_error_rad);
  }
  const controller::RosControlCounters& c = s.ros;
  std::printf(
      "ros2: states received %llu, accepted %llu, rejected %llu (missing name %llu, named twice "
      "%llu, lengths %llu, non-finite %llu, stamp %llu), name orders %llu, commands published "
      "%llu, stream timeouts %llu\n",
      static_cast<unsigned long long>(c.states_received),
      static_cast<unsigned long long>(c.map.accepted),
      static_cast<unsigned long long>(c.map.rejected()),
      static_cast<unsigned long long>(c.map.missing_name),
      static_cast<unsigned long long>(c.map.duplicate_name),
      static_cast<unsigned long long>(c.map.length_mismatch),
      static_cast<unsigned long long>(c.map.not_finite),
      static_cast<unsigned long long>(c.map.stamp_not_increasing),
      static_cast<unsigned long long>(c.map.remaps),
      static_cast<unsigned long long>(c.commands_published),
      static_cast<unsigned long long>(c.stream_timeouts));
  std::fflush(stdout);
  return kExitOk;
}

void AddControlCommand(CLI::App& app, SubcommandList& list) {
  struct State {
    NodeCliOptions node;
    std::string compensator;
    std::string compensator_file;
    std::string mode{"lockstep"};
    double duration_s{0.0};
    double idle_exit_s{0.0};
    double startup_timeout_s{30.0};
    int command_readers{1};
    int diagnostics_readers{0};
    std::string record_dir;
    std::string timing_dir;
    int rt_priority{0};
    int cpu{-1};
    StallCliOptions stall;
    MemoryCliOptions memory;
    std::string interface { "stiction" };
    controller::RosControlOptions ros;
    std::string ros_joint_names;
    std::string ros_effort{"measured"};
    double command_timeout_ms{50.0};
    std::string ros_qos_file;
    std::string ros_profile{"ros2_control"};
  };
  auto st = std::make_shared<State>();
  st->ros_qos_file = DefaultConfigDir() + "/qos/ros2_control.xml";
  CLI::App* cmd = app.add_subcommand(
      "control",
      "Run the compensators of scenario lanes as one DDS participant (one per lane).\n"
      "Examples:\n"
      "  stiction control --config config/scenarios/paper.yaml --lane srwnn --compensator srwnn\n"
      "  stiction control --config config/scenarios/paper.yaml --lanes all\n"
      "  stiction control --interface ros2 --config config/scenarios/arm.yaml --lanes j1,j2 \\\n"
      "    --ros-joint-names shoulder,elbow --ros-command-topic rt/effort_controller/commands");
  AddNodeOptions(*cmd, st->node, DefaultConfigDir() + "/qos/control_loop.xml", "control_loop");
  cmd->add_option("--interface", st->interface,
                  "stiction (the joint's own topics) | ros2 (a ros2_control robot: "
                  "sensor_msgs/JointState in, std_msgs/Float64MultiArray efforts out)")
      ->check(CLI::IsMember({"stiction", "ros2"}))
      ->capture_default_str();
  cmd->add_option("--ros-joint-states-topic", st->ros.joint_states_topic,
                  "ros2: the robot's JointState topic (DDS name: rt/ + the ROS name)")
      ->capture_default_str();
  cmd->add_option("--ros-command-topic", st->ros.command_topic,
                  "ros2: the effort controller's Float64MultiArray topic")
      ->capture_default_str();
  cmd->add_option("--ros-joint-names", st->ros_joint_names,
                  "ros2: the robot's joint of each lane, a,b,c in lane order = the effort "
                  "controller's joints order (default: the lane names)");
  cmd->add_option("--ros-effort", st->ros_effort,
                  "ros2: what the robot's JointState.effort is: measured (a torque measurement, "
                  "or none: not used) | applied (the effort it applied: a simulator, "
                  "mock_components, stiction joint --interface ros2; a lane does not learn on a "
                  "state whose effort says its last command was not applied)")
      ->check(CLI::IsMember({"measured", "applied"}))
      ->capture_default_str();
  cmd->add_option("--command-timeout-ms", st->command_timeout_ms,
                  "ros2: no accepted joint state for this long: stop publishing until states "
                  "return")
      ->check(PositiveNumber())
      ->capture_default_str();
  cmd->add_option("--ros-qos", st->ros_qos_file,
                  "ros2: Fast DDS XML file with the ROS 2 endpoints' profiles")
      ->capture_default_str();
  cmd->add_option("--ros-profile", st->ros_profile,
                  "ros2: profile NAME: NAME_reader (joint states), NAME_writer (efforts)")
      ->capture_default_str();
  std::vector<std::string> feedback_kinds;
  std::string default_files;
  for (const config::CompensatorKind& kind : config::RegisteredCompensators()) {
    if (!kind.feedback_control) continue;
    feedback_kinds.push_back(kind.name);
    if (*kind.default_file != '\0') {
      default_files += (default_files.empty() ? "" : ", ") + std::string(kind.default_file);
    }
  }
  cmd->add_option("--compensator", st->compensator,
                  config::CompensatorNames(true) +
                      ": must match the lane's compensator, or, for a lane not in the scenario, "
                      "picks its shipped config/compensators/ file (" +
                      default_files + ")")
      ->check(CLI::IsMember(feedback_kinds));
  cmd->add_option("--compensator-config", st->compensator_file,
                  "compensator YAML (overrides the lane's)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--mode", st->mode, "lockstep (answer every state) | realtime (the newest)")
      ->check(CLI::IsMember({"lockstep", "realtime"}))
      ->capture_default_str();
  cmd->add_option("--duration", st->duration_s, "simulated seconds (default: the scenario's)")
      ->check(PositiveNumber());
  cmd->add_option("--command-readers", st->command_readers,
                  "answer nothing before the command topic has this many readers (joint, "
                  "recorder)")
      ->check(CLI::Range(0, 64))
      ->capture_default_str();
  cmd->add_option("--diagnostics-readers", st->diagnostics_readers,
                  "... and the diagnostics topic this many (recorder)")
      ->check(CLI::Range(0, 64))
      ->capture_default_str();
  cmd->add_option("--idle-exit", st->idle_exit_s,
                  "exit after this many seconds without joint state (default: keep idling)")
      ->check(PositiveNumber());
  cmd->add_option("--startup-timeout", st->startup_timeout_s, "discovery bound [s]")
      ->check(PositiveNumber())
      ->capture_default_str();
  cmd->add_option("--record", st->record_dir,
                  "write every command and diagnostics sample to DIR/<lane>.{torque_command,"
                  "diagnostics}.csv at the end");
  cmd->add_option("--timing", st->timing_dir,
                  "stamp every answered state (receipt, compensator, command write) and write "
                  "DIR/<lane>.control_timing.csv at the end");
  cmd->add_option("--cpu", st->cpu,
                  "run every thread of the node on this CPU (set before any DDS entity exists)")
      ->check(CLI::Range(0, 1023));
  cmd->add_option("--rt-priority", st->rt_priority,
                  "SCHED_FIFO priority for the node's threads (1..99; needs root)")
      ->check(CLI::Range(0, 99));
  AddStallOptions(*cmd, st->stall);
  AddMemoryOptions(*cmd, st->memory);
  list.push_back(
      {cmd, [st](spdlog::logger& log) {
         controller::ControllerNodeOptions o;
         o.inject_stall = st->stall.ToInjection();
         o.record_dir = st->record_dir;
         RequireWritableDirectory(o.record_dir, "--record");
         o.timing_dir = st->timing_dir;
         RequireWritableDirectory(o.timing_dir, "--timing");
         o.scenario = LoadNodeScenario(st->node, st->compensator_file.empty(), log);
         OverrideDuration(o.scenario, st->duration_s);
         if (!st->node.lanes.empty()) {
           // Several lanes: each runs its own compensator of the scenario.
           if (!st->compensator_file.empty() || !st->compensator.empty()) {
             throw core::ConfigError(
                 "--compensator and --compensator-config name one lane's compensator: "
                 "use them with --lane, not --lanes");
           }
           for (const std::string& name : NodeLanes(o.scenario, st->node, false)) {
             o.lanes.push_back({name, FindLane(o.scenario, name)->compensator});
           }
         } else {
           if (st->node.lane.empty()) NodeLanes(o.scenario, st->node, false);  // throws
           const core::LaneSpec* lane = FindLane(o.scenario, st->node.lane);
           controller::ControllerLaneOptions one{st->node.lane, {}};
           if (!st->compensator_file.empty()) {
             one.compensator = config::LoadCompensatorFile(st->compensator_file,
                                                           ConfigOptionsFor(st->node.fit_dir));
           } else if (lane != nullptr) {
             one.compensator = lane->compensator;
           } else if (const config::CompensatorKind* kind =
                          config::FindCompensatorKind(st->compensator);
                      kind != nullptr && *kind->default_file != '\0') {
             one.compensator = config::LoadCompensatorFile(DefaultConfigDir() + "/compensators/" +
                                                           kind->default_file);
           } else {
             throw core::ConfigError("--lane " + st->node.lane + " is not a lane of " +
                                     st->node.config_file + " (" + LaneNames(o.scenario) +
                                     "); name one, or give --compensator-config FILE");
           }
           const std::string type = one.compensator.type;
           if (!st->compensator.empty() && st->compensator != type) {
             throw core::ConfigError("--compensator " + st->compensator +
                                     " does not match the lane's compensator (" + type + ")");
           }
           o.lanes.push_back(one);
         }
         if (st->interface == "ros2") return RunRos2Control(*st, o, log);
         o.topic_suffix = st->node.topic_suffix;
         o.domain_id = st->node.domain_id;
         o.drop_data_percent = static_cast<std::uint8_t>(st->node.drop_data_percent);
         o.realtime = st->mode == "realtime";
         o.idle_exit_s = st->idle_exit_s;
         o.command_readers = st->command_readers;
         o.diagnostics_readers = st->diagnostics_readers;
         o.startup_timeout_s = st->startup_timeout_s;
         o.qos = LoadQosOrConfigError(st->node, true, true);
         o.memory = st->memory.Resolve();
         ApplyCpu(st->cpu, log);
         ApplyRealtimePriority(st->rt_priority, log);
         ApplyStartMemory(o.memory, log);
         dds::ShutdownSignal shutdown;
         const controller::ControllerRunSummary s = controller::RunControllerNode(
             o, shutdown, std::shared_ptr<spdlog::logger>(&log, [](auto*) {}));
         for (const controller::ControllerLaneSummary& lane : s.lanes) {
           std::printf(
               "control %s (%s): %s; answered %llu, skipped %llu, rejected "
               "inputs %llu, limited %llu, restarts %llu\n",
               lane.lane.c_str(), lane.compensator.c_str(), s.stop_reason.c_str(),
               static_cast<unsigned long long>(lane.answered_states),
               static_cast<unsigned long long>(lane.skipped_states),
               static_cast<unsigned long long>(lane.rejected_inputs),
               static_cast<unsigned long long>(lane.clamped_commands),
               static_cast<unsigned long long>(lane.joint_restarts));
         }
         std::printf("control: %s\n", dds::Describe(s.memory_in_loop).c_str());
         std::fflush(stdout);
         return kExitOk;
       }});
}

void AddRecordCommand(CLI::App& app, SubcommandList& list) {
  struct State {
    NodeCliOptions node;
    std::string out_dir{"out/record"};
    double duration_s{0.0};
    double timeout_s{0.0};
    int rt_priority{0};
  };
  auto st = std::make_shared<State>();
  CLI::App* cmd =
      app.add_subcommand("record",
                         "Record every lane's joint state, torque commands and diagnostics to CSV\n"
                         "(one file per topic and lane, time first).\n"
                         "Example:\n"
                         "  stiction record --config config/scenarios/paper.yaml --out out/record");
  AddNodeOptions(*cmd, st->node, DefaultConfigDir() + "/qos/recorder.xml", "recorder");
  cmd->add_option("--out", st->out_dir, "output directory")->capture_default_str();
  cmd->add_option("--duration", st->duration_s, "simulated seconds (default: the scenario's)")
      ->check(PositiveNumber());
  cmd->add_option("--timeout", st->timeout_s, "stop after this many wall seconds")
      ->check(PositiveNumber());
  cmd->add_option("--rt-priority", st->rt_priority,
                  "SCHED_FIFO priority for the recorder's threads (1..99; needs root), so "
                  "real-time nodes cannot starve it")
      ->check(CLI::Range(0, 99));
  list.push_back(
      {cmd, [st](spdlog::logger& log) {
         const core::ScenarioParams scenario = LoadNodeScenario(st->node, true, log);
         recorder::RecorderOptions o;
         o.lanes = NodeLanes(scenario, st->node, true);
         const double duration = st->duration_s > 0.0 ? st->duration_s : scenario.duration_s;
         o.servo_period_s = scenario.servo_period_s;
         o.expected_states =
             static_cast<std::uint64_t>(std::llround(duration / o.servo_period_s)) + 1;
         o.topic_suffix = st->node.topic_suffix;
         o.domain_id = st->node.domain_id;
         o.out_dir = st->out_dir;
         o.timeout_s = st->timeout_s;
         o.qos = LoadQosOrConfigError(st->node, false, true);
         ApplyRealtimePriority(st->rt_priority, log);
         std::error_code ec;
         std::filesystem::create_directories(o.out_dir, ec);
         if (ec) {
           throw std::runtime_error("cannot create '" + o.out_dir + "': " + ec.message());
         }
         dds::ShutdownSignal shutdown;
         const recorder::RecorderSummary s = recorder::RunRecorderNode(
             o, shutdown, std::shared_ptr<spdlog::logger>(&log, [](auto*) {}));
         for (const recorder::LaneRecordCount& c : s.lanes) {
           std::printf(
               "record %s: %llu states, %llu commands, %llu diagnostics -> "
               "%s\n",
               c.lane.c_str(), static_cast<unsigned long long>(c.states),
               static_cast<unsigned long long>(c.commands),
               static_cast<unsigned long long>(c.diagnostics),
               dds::JointStateCsv(o.out_dir, c.lane).c_str());
         }
         std::printf("record: %s (%s)\n", s.complete ? "complete" : "INCOMPLETE",
                     s.stop_reason.c_str());
         std::fflush(stdout);
         return s.complete || shutdown.requested() ? kExitOk : kExitRuntime;
       }});
}

}  // namespace stiction::cli
