#include "stiction/joint/ros_effort_command.h"

#include <cmath>

namespace stiction::joint {

static_assert(static_cast<std::size_t>(RosCommandVerdict::kTooOld) + 1 == kRosCommandVerdicts,
              "kRosCommandVerdicts counts every RosCommandVerdict");

const char* RosCommandVerdictName(RosCommandVerdict verdict) {
  switch (verdict) {
    case RosCommandVerdict::kAccept:
      return "accepted";
    case RosCommandVerdict::kWrongSize:
      return "wrong size";
    case RosCommandVerdict::kNotFinite:
      return "not finite";
    case RosCommandVerdict::kTooOld:
      return "older than the command timeout";
  }
  return "?";
}

RosCommandVerdict CheckRosCommand(const double* data, std::size_t size, std::size_t joints,
                                  std::int64_t age_ns, std::int64_t timeout_ns) noexcept {
  if (size != joints || size > kMaxRosJoints) return RosCommandVerdict::kWrongSize;
  for (std::size_t i = 0; i < size; ++i) {
    if (!std::isfinite(data[i])) return RosCommandVerdict::kNotFinite;
  }
  if (age_ns > timeout_ns) return RosCommandVerdict::kTooOld;
  return RosCommandVerdict::kAccept;
}

}  // namespace stiction::joint
