#pragma once

// The lane CSV format, defined once: the columns `stiction compare` and
// `stiction excite` write (cli::LaneCsvWriter) and the identification's strict
// reader expects. Time first, one column per signal, SI units in the names.

#include <array>
#include <cstddef>

#include "stiction/core/scenario.h"

namespace stiction::io {

/// Column index of each signal in a lane CSV row.
enum class LaneColumn : std::size_t {
  kTime,
  kDesiredPosition,
  kDesiredVelocity,
  kDesiredAcceleration,
  kPosition,
  kMeasuredPosition,
  kVelocity,
  kTrackingError,
  kFilteredError,
  kCommandedTorque,
  kAppliedTorque,
  kFriction,
  kFrictionEstimate,
  kLoadTorque,
  kBristleState,
  kWeightNorm,
};

inline constexpr std::size_t kLaneColumnCount = 16;

/// Header names, in column order.
inline constexpr std::array<const char*, kLaneColumnCount> kLaneColumnNames = {
    "time_s",
    "desired_position_rad",
    "desired_velocity_rad_s",
    "desired_acceleration_rad_s2",
    "position_rad",
    "measured_position_rad",
    "velocity_rad_s",
    "tracking_error_rad",
    "filtered_error_rad_s",
    "commanded_torque_nm",
    "applied_torque_nm",
    "friction_nm",
    "friction_estimate_nm",
    "load_torque_nm",
    "bristle_state_rad",
    "weight_norm"};

inline constexpr const char* LaneColumnName(LaneColumn column) {
  return kLaneColumnNames[static_cast<std::size_t>(column)];
}

/// The values of one row, in column order. NaN means an empty cell (only
/// weight_norm is ever NaN: a compensator without weights).
inline std::array<double, kLaneColumnCount> LaneCsvValues(const core::LaneSample& s) {
  return {s.time_s,
          s.desired.position_rad,
          s.desired.velocity_rad_s,
          s.desired.acceleration_rad_s2,
          s.position_rad,
          s.measured_position_rad,
          s.velocity_rad_s,
          s.tracking_error_rad,
          s.filtered_error_rad_s,
          s.commanded_torque_nm,
          s.applied_torque_nm,
          s.friction_nm,
          s.friction_estimate_nm,
          s.load_torque_nm,
          s.bristle_state_rad,
          s.weight_norm};
}

}  // namespace stiction::io
