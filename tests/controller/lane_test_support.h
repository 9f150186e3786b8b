#pragma once

// What the controller's unit tests build their lanes from: the paper's
// trajectory, a PD-type law, and a lane at 1 kHz with a 10 N·m limit.

#include <cstdint>
#include <memory>
#include <utility>

#include "stiction/controller/lane_controller.h"
#include "stiction/core/compensator.h"
#include "stiction/core/trajectory.h"

namespace stiction::controller::test {

constexpr double kTs = 0.001;    // [s]
constexpr double kLimit = 10.0;  // [N·m]

/// θd = 0.05 sin(2π t / 6) rad.
inline core::TrajectoryParams PaperSine() {
  core::TrajectoryParams t;
  t.type = core::TrajectoryType::kSine;
  t.amplitude_rad = 0.05;
  t.period_s = 6.0;
  return t;
}

inline std::unique_ptr<core::Compensator> Pd(double kv = 40.0, double lambda = 5.0) {
  core::FeedbackParams f;
  f.kv_nm_s_rad = kv;
  f.lambda_per_s = lambda;
  return std::make_unique<core::PdCompensator>(f);
}

/// `compensator` on PaperSine() for `cycles` servo cycles of kTs, limited to kLimit.
inline LaneController Make(std::unique_ptr<core::Compensator> compensator,
                           std::uint64_t cycles = 100000) {
  return LaneController(std::move(compensator), PaperSine(), kTs, cycles, kLimit, RecoveryParams{});
}

}  // namespace stiction::controller::test
