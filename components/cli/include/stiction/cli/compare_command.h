#pragma once

#include <spdlog/logger.h>

#include <cstdint>
#include <memory>
#include <string>

#include "stiction/cli/transport.h"
#include "stiction/dds/fault_injection.h"

namespace stiction::cli {

struct CompareOptions {
  std::string scenario_file;
  /// --joint FILE: run the scenario on this joint instead of its own (a twin
  /// from `stiction fit --joint-out`); lanes with a joint of their own keep it.
  std::string joint_file;
  std::string out_dir{"out"};
  Transport transport{Transport::kInProcess};
  std::uint32_t domain_id{0};
  double timeout_s{0.0};
  int rt_priority{-1};  // see DdsRunOptions
  int drop_data_percent{0};
  dds::StallInjection joint_stall;    // --inject-stall-ms ... --inject-stall-node joint
  dds::StallInjection control_stall;  // ... --inject-stall-node control
  bool allow_overcommit{false};       // --allow-overcommit
  int lanes_per_process{0};           // --lanes-per-process (0: all lanes in one)
  bool record_wire{true};             // !--no-recorder
  std::string fit_dir;  // --fit-dir; empty: $STICTION_FIT_DIR, else out/identification
  /// --leave-out-unfitted: a lane whose fitted friction file is missing is left
  /// out with a warning (as the suite does) instead of failing the run.
  bool leave_out_unfitted{false};
};

/// `stiction compare`: loads and validates the scenario (nothing is written if
/// it is bad), runs every lane against an identical joint, prints the Markdown
/// table and writes DIR/report.json, DIR/report.md and DIR/<lane>.csv. With a
/// joint file, the scenario it runs is first written as DIR/scenario.yaml (the
/// scenario rebased onto that joint, which the DDS nodes load too).
/// Throws core::ConfigError for bad input, std::runtime_error for I/O.
void RunCompare(const CompareOptions& options, spdlog::logger& log);

}  // namespace stiction::cli
