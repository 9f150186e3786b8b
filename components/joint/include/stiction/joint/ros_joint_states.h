#pragma once

// The joint's ROS 2 mirror: sensor_msgs/msg/JointState (DDS type
// sensor_msgs::msg::dds_::JointState_, idl/ros2/) on rt/joint_states, so ROS 2
// tools see the stiction joints. Published beside the fixed-size control-loop
// state, decimated, from the same publish path.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace spdlog {
class logger;
}

namespace stiction::wire {
class JointState;
}

namespace stiction::dds {
class Participant;
}

namespace stiction::joint {

/// Which clock the header stamp is on.
enum class RosStampClock {
  /// The simulated time of the state (lockstep: the run is not on the wall
  /// clock; a ROS tool sees time from 0, as with use_sim_time).
  kSimulated,
  /// The system clock (CLOCK_REALTIME, as a ROS node's clock) at the state's
  /// scheduled tick: the wall time of the first published state plus the
  /// simulated time (real time: ticks are start + k·Ts).
  kSystem,
};

/// `stiction joint --ros-*`.
struct RosMirrorOptions {
  double rate_hz{100.0};  // 0 turns the mirror off
  /// ROS 2's /joint_states, whatever --topic-suffix the loop's own topics get:
  /// `ros2 topic echo /joint_states` during a compare sees every lane.
  std::string topic{"rt/joint_states"};
  /// JointState.name, one per lane of the process in lane order; empty: the
  /// lane names.
  std::vector<std::string> joint_names;
  std::string frame_id;        // header.frame_id; may be empty
  std::string writer_profile;  // a loaded <data_writer> profile; empty: defaults
  int readers{0};              // the joint starts when this many mirror readers matched too
  RosStampClock stamp_clock{RosStampClock::kSimulated};
};

/// Every how many servo cycles the mirror publishes: round(servo rate /
/// rate_hz), 0 when rate_hz is 0 (off). Throws core::ValidationError with key
/// "ros.rate_hz" (JointNodeOptions::ros) if the rate is negative, not finite,
/// or above the servo rate.
std::uint64_t RosMirrorDecimation(double servo_period_s, double rate_hz);

/// builtin_interfaces/msg/Time of `time_ns` nanoseconds: sec = floor(t / 1 s),
/// nanosec = the rest (always 0 .. 999999999, also for negative times).
struct RosTime {
  std::int32_t sec{0};
  std::uint32_t nanosec{0};
};
RosTime ToRosTime(std::int64_t time_ns) noexcept;

/// Simulated seconds to nanoseconds, rounded to the nearest nanosecond.
std::int64_t SimTimeNs(double sim_time_s) noexcept;

/// The writer of the mirror, on the joint's participant. One message carries
/// every joint of the process, as a robot's joint_state_broadcaster does.
/// Holds one preallocated message (the names set once, the three value
/// sequences sized to the joints), so OnStates() does not allocate.
///
/// Published fields, per joint i in lane order: name[i], position[i] = the
/// measured (encoder) position [rad] — what a ROS user of a real drive sees
/// —, velocity[i] = the joint's velocity [rad/s], effort[i] = the applied
/// torque [N·m]; header.stamp per RosStampClock, header.frame_id.
class RosJointStatesMirror {
 public:
  /// Throws dds::DdsError if the writer cannot be created,
  /// core::ValidationError for a bad rate (see RosMirrorDecimation) or when
  /// options.joint_names is neither empty nor one name per lane (key
  /// "ros.joint_names"). Not constructed when the rate is 0.
  RosJointStatesMirror(dds::Participant& participant, const RosMirrorOptions& options,
                       double servo_period_s, const std::vector<std::string>& lanes);
  ~RosJointStatesMirror();
  RosJointStatesMirror(const RosJointStatesMirror&) = delete;
  RosJointStatesMirror& operator=(const RosJointStatesMirror&) = delete;

  /// Called with the states of every lane of one cycle (same sequence, lane
  /// order), cycle after cycle; publishes the cycles whose sequence is a
  /// multiple of the decimation. Never throws.
  void OnStates(const wire::JointState* states, std::size_t count) noexcept;

  /// The topic it writes ("rt/joint_states" + suffix).
  const std::string& topic() const noexcept;
  /// header.stamp minus the simulated time of the state [ns]: 0 on the
  /// simulated clock; on the system clock, its reading at simulated time 0
  /// (set by the first published state; 0 before it).
  std::int64_t stamp_epoch_ns() const noexcept;
  /// Samples written so far.
  std::uint64_t published() const noexcept;
  /// Readers matched now (ROS tools, other vendors' readers).
  int MatchedReaders() const noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace stiction::joint
