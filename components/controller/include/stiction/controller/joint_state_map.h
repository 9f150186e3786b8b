#pragma once

// From a ROS 2 sensor_msgs/JointState (all of a robot's joints, by name, in
// the broadcaster's order) to the lanes of a controller (its joints, in the
// order the robot's effort controller expects them), without DDS. The node
// hands it the message's arrays; the unit tests plain vectors.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace stiction::controller {

/// What JointStateMap::Map() made of one message.
enum class JointStateVerdict {
  kAccepted,            // every configured joint's position is in positions_rad()
  kMissingName,         // a configured joint is not in name[] (missing_joint())
  kDuplicateName,       // a configured joint is named twice in name[]
  kLengthMismatch,      // position[] is not as long as name[], or velocity[] neither empty nor
  kNotFinite,           // a configured joint's position is NaN or infinite
  kStampNotIncreasing,  // header.stamp is not after the previous accepted state's
};

/// "accepted", "missing joint name", ...
const char* VerdictName(JointStateVerdict verdict);

struct JointStateMapCounters {
  std::uint64_t accepted{0};
  std::uint64_t missing_name{0};
  std::uint64_t duplicate_name{0};
  std::uint64_t length_mismatch{0};
  std::uint64_t not_finite{0};
  std::uint64_t stamp_not_increasing{0};
  std::uint64_t remaps{0};    // name orders seen (the first message's counts as one)
  std::uint64_t restarts{0};  // the robot's clock went back kRestartBackstepNs or more
  std::uint64_t rejected() const {
    return missing_name + duplicate_name + length_mismatch + not_finite + stamp_not_increasing;
  }
};

/// The configured joints' positions in a JointState, and its time.
///
/// The index of each configured joint in name[] is cached with the name
/// order it was found in: a message with the same names in the same order
/// (the normal case: a broadcaster never changes them) costs one string
/// comparison per name and no allocation; a new order is mapped again.
///
/// Time: t = header.stamp − the stamp of the first accepted state [s], so a
/// robot at any rate, regular or not, gives the compensators its real dt.
/// A stamp that goes back by kRestartBackstepNs or more is a restarted robot
/// (or a simulation clock started again), not a reordered message: the time
/// origin moves to it (t = 0 again) and run_id() changes, so the lanes start
/// a new run (compensators reset, the trajectory from its start). A smaller
/// step back is rejected (kStampNotIncreasing).
class JointStateMap {
 public:
  static constexpr std::int64_t kRestartBackstepNs = 500'000'000;  // 0.5 s

  /// `joint_names`: the controller's joints, in lane order (the order of the
  /// effort command). Throws core::ValidationError (key "joint_names") if
  /// empty, or a name is empty or given twice.
  explicit JointStateMap(std::vector<std::string> joint_names);

  /// Maps one message. On kAccepted, positions_rad(), time_s() and dt_s()
  /// describe it; on any other verdict nothing but the counters changes.
  /// Never throws; allocates only when the name order changes.
  JointStateVerdict Map(const std::vector<std::string>& name, const std::vector<double>& position,
                        const std::vector<double>& velocity, std::int64_t stamp_ns) {
    return Map(name, position, velocity, {}, stamp_ns);
  }
  /// As above, with JointState.effort: the effort each joint applied over the
  /// period before the state (joint_state_broadcaster's effort interface).
  /// An effort array that is not one finite value per name is taken as no
  /// effort reported (has_efforts() false); it does not reject the state.
  JointStateVerdict Map(const std::vector<std::string>& name, const std::vector<double>& position,
                        const std::vector<double>& velocity, const std::vector<double>& effort,
                        std::int64_t stamp_ns);

  const std::vector<std::string>& joint_names() const { return joint_names_; }
  /// θm of configured joint i [rad], of the last accepted message.
  const std::vector<double>& positions_rad() const { return positions_rad_; }
  /// The applied effort of configured joint i [N·m], of the last accepted
  /// message; meaningful only when has_efforts().
  const std::vector<double>& efforts_nm() const { return efforts_nm_; }
  bool has_efforts() const { return has_efforts_; }
  /// Time of the last accepted message since the first one [s].
  double time_s() const { return time_s_; }
  /// Since the accepted message before it [s]; 0 for the first.
  double dt_s() const { return dt_s_; }
  /// kMissingName / kDuplicateName / kNotFinite: which configured joint.
  const std::string& offending_joint() const { return joint_names_[offending_]; }
  const JointStateMapCounters& counters() const { return counters_; }
  /// 1 for the first run of the robot's clock, +1 at each restart (never 0:
  /// LaneStateSample::source_id).
  std::uint64_t run_id() const { return counters_.restarts + 1; }

 private:
  JointStateVerdict Remap(const std::vector<std::string>& name);
  JointStateVerdict Count(JointStateVerdict verdict);

  std::vector<std::string> joint_names_;
  std::vector<std::string> cached_order_;  // name[] the indices were found in
  std::vector<std::size_t> index_;         // configured joint i → its index in name[]
  JointStateVerdict cached_verdict_{JointStateVerdict::kAccepted};  // of that order
  bool have_order_{false};
  std::vector<double> positions_rad_;
  std::vector<double> efforts_nm_;
  bool has_efforts_{false};
  bool have_epoch_{false};
  std::int64_t epoch_ns_{0};
  std::int64_t previous_ns_{0};
  double time_s_{0.0};
  double dt_s_{0.0};
  std::size_t offending_{0};
  JointStateMapCounters counters_;
};

}  // namespace stiction::controller
