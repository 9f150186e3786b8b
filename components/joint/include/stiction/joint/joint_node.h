#pragma once

#include <spdlog/logger.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "stiction/core/scenario.h"
#include "stiction/dds/fault_injection.h"
#include "stiction/dds/lane_topics.h"
#include "stiction/dds/realtime_memory.h"
#include "stiction/dds/shutdown_signal.h"
#include "stiction/joint/joint_lane.h"
#include "stiction/joint/ros_effort_command.h"
#include "stiction/joint/ros_joint_states.h"

namespace stiction::joint {

enum class TimingMode {
  /// Publish state k, wait (bounded) for the command answering k, step,
  /// publish k+1: a DDS run reproduces the in-process run sample for sample.
  kLockstep,
  /// Tick at the servo rate on an absolute monotonic schedule: publish state
  /// k, wait at most the answer window for the command answering k, apply the
  /// newest valid command (zero-order hold) over the period.
  kRealtime,
};
const char* TimingModeName(TimingMode mode);

/// Which topics the joint process speaks.
enum class JointInterface {
  /// stiction's own: per lane a fixed-size JointState out and a
  /// TorqueCommand (answering a state's sequence number) in.
  kStiction,
  /// A ros2_control robot's: every lane in one sensor_msgs/JointState
  /// (RosJointStatesMirror, at the servo rate or --ros-rate-hz, stamped with
  /// the system clock) out, std_msgs/Float64MultiArray efforts (one per
  /// lane, in lane order) in. Real time only.
  kRos2,
};

/// `stiction joint --interface ros2`: the effort command side (the joint
/// state side is JointNodeOptions::ros).
struct RosRobotOptions {
  std::string command_topic{"rt/effort_controller/commands"};
  std::string reader_profile;  // a loaded <data_reader> profile; empty: defaults
};

struct JointNodeOptions {
  core::ScenarioParams scenario;  // joints, load, drift, seed, servo period, duration
  /// The lanes this process simulates (lanes of the scenario), in order: one
  /// participant, one loop that ticks every lane each period.
  std::vector<std::string> lanes;
  std::string topic_suffix;
  std::uint32_t domain_id{0};
  dds::NodeQos qos;
  std::uint8_t drop_data_percent{0};  // fault injection, see dds::ParticipantOptions
  TimingMode mode{TimingMode::kLockstep};
  SafetyParams safety;
  int state_readers{1};  // wait for this many state readers before starting
  /// At the end, wait up to this long for reliable readers (the recorder) to
  /// acknowledge every state before the writer goes [s].
  double drain_timeout_s{2.0};
  double startup_timeout_s{30.0};  // discovery bound
  double lockstep_timeout_s{5.0};  // lockstep: bound on waiting for one answer
  /// Real time: after publishing state k the joint waits at most this
  /// fraction of the servo period for the command answering k, then applies
  /// the newest valid command over the period (the rest is the plant's).
  double answer_window_fraction{0.9};
  /// Non-empty: keep every published state in memory (preallocated, no I/O in
  /// the loop) and write DIR/<lane>.joint_state.csv of every lane when the
  /// run ends.
  std::string record_dir;
  /// Lockstep, non-empty: stamp every cycle of every lane (state write and
  /// its return, the answering command's receipt and acceptance, the plant
  /// step; dds::SteadyClockNs(), preallocated, no I/O in the loop) and write
  /// DIR/<lane>.joint_timing.csv when the run ends (`bench latency`'s
  /// breakdown). Refused in real time.
  std::string timing_dir;
  /// The ROS 2 mirror (rate 0: off). Its stamp clock follows the mode:
  /// simulated time in lockstep, the system clock in real time.
  RosMirrorOptions ros;
  /// Real time: behind schedule by more than this many periods (a stalled
  /// process), the loop does not race through the backlog; it re-bases its
  /// schedule on the present (the simulated joint pauses with its process).
  /// 2, not 20 (until session 9): racing through a backlog publishes states
  /// whose answer windows are already over, so the lanes run open loop on
  /// held commands for as long, and a 19.3 ms late wake-up on this VM put
  /// every lane of a transport run into its safe state (no valid command for
  /// 20.7 ms) with a healthy controller: the joint blamed it for its own stall.
  /// The skipped periods still count as late for the overload monitor.
  int max_catch_up_periods{2};
  /// Real time: overload is a late wake-up fraction of at least this over the
  /// last overload_window_periods. The first time, the node leaves
  /// SCHED_FIFO (every thread of the process) and goes on; the second time it
  /// stops (stop_reason "overload", JointRunSummary::overloaded).
  double overload_late_fraction{0.5};
  int overload_window_periods{1000};
  dds::StallInjection inject_stall;  // the loop thread stalls once
  /// kRos2: no stiction topics; `ros` is the joint-state side (its rate
  /// must be > 0; the joint starts once state_readers of its readers and a
  /// command writer matched), `ros_robot` the command side.
  JointInterface interface { JointInterface::kStiction };
  RosRobotOptions ros_robot;
  /// mlockall and the loop thread's stack reserve (PrepareLoopMemory() just
  /// before the first cycle).
  dds::RealtimeMemoryOptions memory;
};

/// One lane's part of a run.
struct JointLaneSummary {
  std::string lane;
  JointLaneCounters counters;
  /// Lockstep: state write → this lane's answer taken, over all cycles [µs].
  double round_trip_median_us{0.0};
  double round_trip_p99_us{0.0};
  double round_trip_max_us{0.0};
};

/// What the run ended with (also printed by `stiction joint`). The timing
/// fields are the process's (one loop ticks every lane); the counters of
/// every lane are in `lanes`, and Total() sums them.
struct JointRunSummary {
  std::vector<JointLaneSummary> lanes;
  std::uint64_t late_cycles{0};  // real-time: wake-ups more than half a period late
  double max_wakeup_lateness_us{0.0};
  double max_write_us{0.0};  // longest state write (a blocked reliable writer shows here)
  /// Lockstep: state write → the last lane's answer taken (a whole cycle of
  /// every lane), over all cycles [µs].
  double round_trip_median_us{0.0};
  double round_trip_p99_us{0.0};
  double round_trip_max_us{0.0};
  double loop_wall_s{0.0};  // time in the loop (after discovery)
  /// --drop-data-percent: the joint's outgoing user DATA messages and how many
  /// the lossy test transport dropped (its incoming loss shows as missing and
  /// late commands).
  std::uint64_t transport_data_messages{0};
  std::uint64_t transport_dropped_messages{0};
  std::uint64_t schedule_resyncs{0};  // real time: backlogs dropped (see max_catch_up_periods)
  std::uint64_t skipped_periods{0};   // ... periods of wall time they held
  bool stepped_down{false};           // left SCHED_FIFO after an overload
  bool overloaded{false};             // stopped: could not keep the period
  bool completed{false};              // ran the whole duration
  std::string stop_reason;
  /// kRos2: the effort commands received, by verdict (every lane's gate
  /// also counts each refused one it took as a rejected command).
  RosCommandCounters ros_commands;
  /// Page faults during the loop, memory at its end.
  dds::MemoryUse memory_in_loop;

  /// Every lane's counters summed (cycles: the largest).
  JointLaneCounters Total() const;
};

/// Runs the simulated joints of options.lanes as one DDS participant until
/// the scenario's duration has been simulated, or shutdown is requested.
/// Every lane has its own topics, gate, safe state and re-arm: one lane's
/// lost controller does not stop the others. Throws
/// core::ConfigError / dds::DdsError before the loop starts (bad options are
/// core::ValidationError whose key() is the field of `options`, e.g. "mode"
/// for kRos2 with lockstep); never throws from inside it.
JointRunSummary RunJointNode(const JointNodeOptions& options, dds::ShutdownSignal& shutdown,
                             std::shared_ptr<spdlog::logger> log);

}  // namespace stiction::joint
