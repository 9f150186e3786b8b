#pragma once

#include <spdlog/logger.h>

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>

#include "stiction/cli/report.h"
#include "stiction/cli/transport.h"
#include "stiction/core/scenario.h"
#include "stiction/dds/fault_injection.h"

namespace stiction::cli {

/// How one scenario is run by `stiction compare` (and each entry of the suite).
struct ScenarioRunOptions {
  Transport transport{Transport::kInProcess};
  std::uint32_t domain_id{0};  // DDS transports only
  std::string topic_suffix;    // DDS transports only
  double timeout_s{0.0};       // DDS transports only; 0: derived from the duration
  int drop_data_percent{0};    // DDS transports: injected DATA loss on UDP, see DdsRunOptions
  int rt_priority{-1};  // SCHED_FIFO priority of the nodes; -1: automatic (see DdsRunOptions)
  dds::StallInjection joint_stall;    // DDS transports: see DdsRunOptions
  dds::StallInjection control_stall;  // DDS transports: see DdsRunOptions
  bool allow_overcommit{false};       // dds-realtime: see DdsRunOptions
  int lanes_per_process{0};           // see DdsRunOptions
  bool record_wire{true};             // DDS transports: see DdsRunOptions
  std::string fit_dir;         // DDS transports: the nodes' --fit-dir (absolute; empty: theirs)
  double duration_scale{1.0};  // DDS transports: how `scenario` was scaled (see DdsRunOptions)
  /// In process: called before each lane runs (index into scenario.lanes).
  /// Over DDS: called once with index 0, all lanes then run at once.
  std::function<void(std::size_t lane_index)> on_lane_start;
  /// In process: called after each lane with its wall time [s].
  std::function<void(std::size_t lane_index, double wall_s)> on_lane_done;
};

/// Runs every lane of a validated scenario against an identical joint and
/// writes `out_dir`/report.json, report.md and <lane>.csv (each through a
/// temporary name). `out_dir` must exist. Returns the report it wrote.
/// Throws std::runtime_error for I/O or a failed DDS run.
Report RunScenarioToDir(const core::ScenarioParams& scenario, const ScenarioRunOptions& options,
                        const std::string& out_dir, spdlog::logger& log);

}  // namespace stiction::cli
