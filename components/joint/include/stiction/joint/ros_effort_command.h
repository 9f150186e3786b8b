#pragma once

// `stiction joint --interface ros2`: what the joint makes of one
// std_msgs/Float64MultiArray effort command of a ros2_control effort group
// controller (rt/<controller>/commands, one effort per joint in the
// configured order), without DDS. The listener checks each message and hands
// the loop a fixed-size copy; the loop passes the accepted efforts through
// each lane's CommandGate (torque limit, safe state, re-arm).

#include <cstddef>
#include <cstdint>

namespace stiction::joint {

/// Why a ROS 2 effort command is refused before any lane sees it. A refused
/// message is counted (RosCommandCounters) and rejected by every lane's gate.
enum class RosCommandVerdict {
  kAccept,
  kWrongSize,  // data.size() is not the number of joints of the process
  kNotFinite,  // some effort is NaN or ±inf
  kTooOld,     // its source timestamp is older than the command timeout
};
/// How many RosCommandVerdict values there are (per-verdict counter arrays).
inline constexpr std::size_t kRosCommandVerdicts = 4;
/// "accepted", "wrong size", "not finite", "older than the command timeout".
const char* RosCommandVerdictName(RosCommandVerdict verdict);

/// The most joints one process can take ROS 2 commands for (the fixed size of
/// RosEffortCommand, which the loop copies without allocating).
inline constexpr std::size_t kMaxRosJoints = 64;

/// The verdict on a command with `size` efforts `data` for `joints` joints,
/// `age_ns` after its source timestamp (negative: the writer's clock is
/// ahead; taken as 0), with the command timeout `timeout_ns`. The checks run
/// in the order of RosCommandVerdict. Never throws, never allocates.
RosCommandVerdict CheckRosCommand(const double* data, std::size_t size, std::size_t joints,
                                  std::int64_t age_ns, std::int64_t timeout_ns) noexcept;

/// One checked command as the loop takes it: plain values, trivially
/// copyable (dds::LatestBox copies it without allocating).
struct RosEffortCommand {
  RosCommandVerdict verdict{RosCommandVerdict::kAccept};
  std::uint32_t size{0};              // data.size() of the message
  std::int64_t received_ns{0};        // steady clock when the listener took it [ns]
  double effort_nm[kMaxRosJoints]{};  // [N·m], the first min(size, kMaxRosJoints)
};

/// What the joint counted of the ROS 2 commands it received (every message,
/// also those a newer one replaced before the loop took them).
struct RosCommandCounters {
  std::uint64_t received{0};
  std::uint64_t accepted{0};
  std::uint64_t wrong_size{0};
  std::uint64_t not_finite{0};
  std::uint64_t too_old{0};
  /// Taken in a cycle that published a state, but received before that
  /// state was written: it cannot answer it (a ROS command has no sequence
  /// number; this is the nearest the joint can tell a late answer).
  std::uint64_t before_state{0};
  std::uint64_t rejected() const { return wrong_size + not_finite + too_old; }
};

}  // namespace stiction::joint
