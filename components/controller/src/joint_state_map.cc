#include "stiction/controller/joint_state_map.h"

#include <algorithm>
#include <cmath>

#include "stiction/core/errors.h"

namespace stiction::controller {

const char* VerdictName(JointStateVerdict verdict) {
  switch (verdict) {
    case JointStateVerdict::kAccepted:
      return "accepted";
    case JointStateVerdict::kMissingName:
      return "missing joint name";
    case JointStateVerdict::kDuplicateName:
      return "joint named twice";
    case JointStateVerdict::kLengthMismatch:
      return "array lengths differ";
    case JointStateVerdict::kNotFinite:
      return "non-finite position";
    case JointStateVerdict::kStampNotIncreasing:
      return "stamp not after the previous state's";
  }
  return "?";
}

namespace {

// The constructor's argument, the field its errors name.
constexpr const char* kField = "joint_names";

}  // namespace

JointStateMap::JointStateMap(std::vector<std::string> joint_names)
    : joint_names_(std::move(joint_names)) {
  if (joint_names_.empty())
    throw core::ValidationError(kField, std::string(kField) + ": no joint named");
  for (std::size_t i = 0; i < joint_names_.size(); ++i) {
    if (joint_names_[i].empty()) {
      throw core::ValidationError(
          kField, std::string(kField) + ": joint " + std::to_string(i) + " has no name");
    }
    if (std::find(joint_names_.begin(), joint_names_.begin() + static_cast<std::ptrdiff_t>(i),
                  joint_names_[i]) != joint_names_.begin() + static_cast<std::ptrdiff_t>(i)) {
      throw core::ValidationError(
          kField, std::string(kField) + ": joint " + joint_names_[i] + " is named twice");
    }
  }
  index_.assign(joint_names_.size(), 0);
  positions_rad_.assign(joint_names_.size(), 0.0);
  efforts_nm_.assign(joint_names_.size(), 0.0);
}

JointStateVerdict JointStateMap::Count(JointStateVerdict verdict) {
  switch (verdict) {
    case JointStateVerdict::kAccepted:
      ++counters_.accepted;
      break;
    case JointStateVerdict::kMissingName:
      ++counters_.missing_name;
      break;
    case JointStateVerdict::kDuplicateName:
      ++counters_.duplicate_name;
      break;
    case JointStateVerdict::kLengthMismatch:
      ++counters_.length_mismatch;
      break;
    case JointStateVerdict::kNotFinite:
      ++counters_.not_finite;
      break;
    case JointStateVerdict::kStampNotIncreasing:
      ++counters_.stamp_not_increasing;
      break;
  }
  return verdict;
}

JointStateVerdict JointStateMap::Remap(const std::vector<std::string>& name) {
  ++counters_.remaps;
  cached_order_ = name;  // the only allocation: a new name order
  have_order_ = true;
  for (std::size_t i = 0; i < joint_names_.size(); ++i) {
    const auto first = std::find(name.begin(), name.end(), joint_names_[i]);
    if (first == name.end()) {
      offending_ = i;
      return cached_verdict_ = JointStateVerdict::kMissingName;
    }
    if (std::find(first + 1, name.end(), joint_names_[i]) != name.end()) {
      offending_ = i;
      return cached_verdict_ = JointStateVerdict::kDuplicateName;
    }
    index_[i] = static_cast<std::size_t>(first - name.begin());
  }
  return cached_verdict_ = JointStateVerdict::kAccepted;
}

JointStateVerdict JointStateMap::Map(const std::vector<std::string>& name,
                                     const std::vector<double>& position,
                                     const std::vector<double>& velocity,
                                     const std::vector<double>& effort, std::int64_t stamp_ns) {
  // sensor_msgs/JointState: each value array is empty or as long as name[];
  // a controller needs the positions.
  if (position.size() != name.size() || (!velocity.empty() && velocity.size() != name.size())) {
    return Count(JointStateVerdict::kLengthMismatch);
  }
  JointStateVerdict verdict = cached_verdict_;
  if (!have_order_ || name != cached_order_) verdict = Remap(name);
  if (verdict != JointStateVerdict::kAccepted) return Count(verdict);
  for (std::size_t i = 0; i < joint_names_.size(); ++i) {
    if (!std::isfinite(position[index_[i]])) {
      offending_ = i;
      return Count(JointStateVerdict::kNotFinite);
    }
  }
  if (have_epoch_ && stamp_ns <= previous_ns_) {
    if (previous_ns_ - stamp_ns < kRestartBackstepNs) {
      return Count(JointStateVerdict::kStampNotIncreasing);
    }
    ++counters_.restarts;  // a new run of the robot's clock: a new time origin
    have_epoch_ = false;
  }
  if (!have_epoch_) {
    have_epoch_ = true;
    epoch_ns_ = stamp_ns;
    previous_ns_ = stamp_ns;
  }
  for (std::size_t i = 0; i < joint_names_.size(); ++i) positions_rad_[i] = position[index_[i]];
  has_efforts_ = effort.size() == name.size();
  for (std::size_t i = 0; has_efforts_ && i < joint_names_.size(); ++i) {
    efforts_nm_[i] = effort[index_[i]];
    has_efforts_ = std::isfinite(efforts_nm_[i]);
  }
  dt_s_ = static_cast<double>(stamp_ns - previous_ns_) * 1e-9;
  time_s_ = static_cast<double>(stamp_ns - epoch_ns_) * 1e-9;
  previous_ns_ = stamp_ns;
  return Count(JointStateVerdict::kAccepted);
}

}  // namespace stiction::controller
